pushlab_session: 1
name: multi-distance-yaw-s1
experiment: multi-distance
manipulation: yaw
support_model: hybrid
push_finger: ff
spring_finger: rf
expected_axis: [0, 0, -1]
camera: camera.yaml
video:
  file: video.mp4
  timestamps: video_timestamps.csv
  fps: 5
  start_time: 0
tag:
  family: tag36h11
  id: 7
  size_m: 0.04
  object_offset_m: [0, 0, 0.02]
biotac:
  file: biotac.csv
  clock_offset_s: -1700000000
  fingers: [ff, mf, rf, lf, th]
pushes: pushes.csv
timing:
  baseline_s: [-0.3, 0]
  samples_s: [0, 0.17, 0.35000000000000003, 0.7000000000000001]
  window_s: [0, 0.7000000000000001]
notes:
  generated_by: pushlab synth
  seed: 1
  duration_scale: 0.1
  camera_distortion: off
