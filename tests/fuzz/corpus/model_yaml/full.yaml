contacts:
  push_mm: [10, -40]
  fixed_mm: [0, 40]
  spring_mm: [30, -40]
stiffness:
  spring_n_per_mm: 1
  fixed_y_n_per_mm: 2
push:
  alpha_deg: 30
  distance_mm: 8
single_support:
  theta_deg: 30
  support_normal_n_per_mm: 2
  support_tangent_n_per_mm: 1
  contact_normal_n_per_mm: 2
  rolling_friction: 0.1
  deformation_n_mm_per_rad: 1000
contact_errors:
  push_mm: [0.3, 0.4]
  fixed_y_mm: 0.2
grasp_forces_n: {push: 1, fixed: 2, spring: 1}
