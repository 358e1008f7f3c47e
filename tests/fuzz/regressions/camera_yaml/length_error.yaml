%YAML:1.0
---
image_width: 160
image_height: 120
camerc_matrix: !!opencv-matrix
   rows: 3
   :
  rows: 3
  cols: 3
  data: [150.39999999999998, 0, 79.04%YAML 2 .39999999999998, 60.72, 0, 0, 1]
distortion_model: plumb_bob
distor½iotortion_coefficients: !!opencv-.nanmaimage_height: 0
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
