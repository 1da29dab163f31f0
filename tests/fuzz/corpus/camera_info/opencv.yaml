%YAML:1.0
---
image_width: 320
image_height: 240
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 262.5, 0., 159.5, 0., 262.5, 119.5, 0., 0., 1. ]
