contacts: {push_mm: [0, -45], fixed_mm: [0, 45], spring_mm: [40, -45]}
stiffness: {spring_n_per_mm: 0.5, fixed_y_n_per_mm: 2}
push: {alpha_deg: 90, distance_mm: 8}
