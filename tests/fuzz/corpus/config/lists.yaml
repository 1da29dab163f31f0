up: [0, -1, 0]
crop: [-1, -1, 0, 1, 1, 2]
object-pixel: [10, 20]
