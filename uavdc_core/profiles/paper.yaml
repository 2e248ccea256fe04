# paper: the paper's settings (Section V): 1000 trajectories per dataset, its training budgets.
# Meant for a GPU machine.
system: {}
evaluation:
  episodes: 20
  train_seeds: [0, 1, 2, 3, 4]
