%YAML:1.0
---NSt6locale5h: 160
ima-0_height: 120
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.5039999999999998e+02, 0., 7.906e+01, 0.,
       1.50399999999«∆œ÷, 6999999999999e+01, 0., 0o., 1. ]
distortion_coefficients: !!opencv-patrix
   rows: 1
   cols:N2cv9Excepti 5
   dt: Yd
   data: [ 0., 0., 0., 0., 0. M
