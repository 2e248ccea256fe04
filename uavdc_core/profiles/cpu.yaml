# cpu: Table III's system; budgets calibrated so that `make book` builds on a 2-core machine
# in under an hour from an empty cache.
system: {}
evaluation:
  episodes: 5
  train_seeds: [0, 1, 2]
