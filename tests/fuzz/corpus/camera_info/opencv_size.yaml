%YAML:1.0
---
imageSize: [ 320, 240 ]
cameraMatrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: f
   data: [ 262.5, 0., 159.5, 0., 262.5, 119.5, 0., 0., 1. ]
