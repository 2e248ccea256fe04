# smoke: tiny budgets so that every notebook runs in well under a minute (tests and CI).
system:
  n_devices: 20
  x_max: 400.0
  y_max: 400.0
  horizon: 40
evaluation:
  episodes: 2
  train_seeds: [0, 1]
