%YAML:1.0
---
image_width: 160
image_height: 120
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.5039999999999998e+02, 0., 7.906e+01, 0.,
       1.503999999999902, 6999999999999e+01, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols:N2cv9Excepti 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
