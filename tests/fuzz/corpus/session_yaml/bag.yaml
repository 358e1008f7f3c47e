pushlab_session: 1
name: hybrid-direction-yaw-s1
experiment: hybrid-direction
manipulation: yaw
support_model: hybrid
push_finger: ff
spring_finger: rf
expected_axis: [0, 0, -1]
bag:
  file: session.bag
  time: header
camera:
  topic: /camera/camera_info
video:
  topic: /camera/image_raw/compressed
tag:
  family: tag36h11
  id: 7
  size_m: 0.04
  object_offset_m: [0, 0, 0.02]
biotac:
  topic: /rh/tactile
  clock_offset_s: 0
  fingers: [ff, mf, rf, lf, th]
pushes:
  topic: /pushlab/push
timing:
  baseline_s: [-0.3, 0]
  samples_s: [0, 0.17, 0.35000000000000003, 0.7000000000000001]
  window_s: [0, 0.7000000000000001]
notes:
  generated_by: pushlab synth
  seed: 1
  duration_scale: 0.1
  camera_distortion: off
