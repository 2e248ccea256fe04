# smoke: tiny budgets so that every notebook runs in well under a minute (tests and CI).
system:
  n_devices: 20
  x_max: 400.0
  y_max: 400.0
  horizon: 40
evaluation:
  episodes: 2
  train_seeds: [0, 1]
  check_episodes: 4     # the budget check on validation episodes of each seed (cpu: 200)
baselines:              # BC, TD3+BC, SAC-N (uavdc_core.learn.baselines): seconds each
  steps: 200
  batch_size: 64
  actor_hidden: 64
  critic_hidden: 64
  critic_layers: 2
  eval_every: 100
  log_every: 1
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.learn.agents): a few seconds each
  total_timesteps: 600
  learning_starts: 200
  net_arch: [32, 32]
  features: covered_data  # as the cpu profile
  batch_size: 64
  buffer_size: 10000
  eval_every: 200
  eval_episodes: 2
dataset:                # offline datasets (uavdc_core.pipeline.datasets)
  n_trajectories: 5
  batch_envs: 5
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.learn.crdt): seconds each
  backbone: smollm2
  n_layers: 1
  context_len: 5
  batch_size: 8
  steps: 20
  lr: 1.0e-3
  critic_lr: 1.0e-3
  critic_hidden: 64
  critic_warmup: 20     # the cpu profile's critic settings, at toy budgets
  critic_precision: fp32
  ema: 0.99            # the cpu profile's averaged weights
  eval_every: 10
studies:                # Section V studies (uavdc_core.pipeline.studies): the base value of each sweep is
  seeds: [0, 1]         # the main comparison's own point (no overrides), so only one new point each
  n_devices: [10, 20]
  d_max: [20.0, 30.0]
  omega_max: [0.8, 1.0]
  height: [60.0, 100.0, 150.0]
  fractions: [0.2, 1.0]
  lora_ranks: [0, 4, "full"]
  context_lens: [3, 5]
  backbone_layers: [1, 2]
