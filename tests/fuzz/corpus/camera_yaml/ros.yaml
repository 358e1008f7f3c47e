image_width: 160
image_height: 120
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [150.39999999999998, 0, 79.04, 0, 150.39999999999998, 60.72, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [150.39999999999998, 0, 79.04, 0, 0, 150.39999999999998, 60.72, 0, 0, 0, 1, 0]
