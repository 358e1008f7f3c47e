pushlab_session: 1
experiment: other
manipulation: pitch
push_finger: ff
video: {file: frames, fps: 30, start_time: 0.5}
tag: {id: 3, size_m: 0.05}
biotac:
  file: mat1_1_bio.csv
  time_unit: ms
  clock_offset_s: -0.25
  columns: {t: timestamp, ff_pdc: pdc, ff_pac: pac*, ff_e: ele*}
notes: {by: hand}
