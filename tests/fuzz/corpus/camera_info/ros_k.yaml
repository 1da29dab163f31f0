image_width: 64
image_height: 48
K: [50, 0, 31.5, 0, 50, 23.5, 0, 0, 1]
