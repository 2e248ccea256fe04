# paper: the paper's settings (Section V): 1000 trajectories per dataset, its training budgets.
# Meant for a GPU machine.
system: {}
evaluation:
  episodes: 20
  train_seeds: [0, 1, 2, 3, 4]
  check_episodes: 200   # the budget check's own episodes (validation episodes of each training seed), as at cpu
baselines:              # BC, TD3+BC, SAC-N (uavdc_core.learn.baselines): the papers' budgets, the paper's critics
  steps: 300000
  batch_size: 256
  critic_hidden: 512
  critic_layers: 3
  eval_every: 5000
  log_every: 100
  device: auto
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.learn.agents): larger budgets and nets
  total_timesteps: 500000
  reward_scale: 50.0
  net_arch: [256, 256]
  features: covered_data  # as the cpu profile: TD3 on the raw observation does not learn
  batch_size: 256
  buffer_size: 500000
  learning_starts: 10000
  train_freq: 1
  gradient_steps: 1
  gamma: 0.99
  eval_every: 25000
  eval_episodes: 10
  val_episodes: 10
  td3_sigma: 0.3
dataset:                # the paper: 1000 trajectories per dataset
  n_trajectories: 1000
  batch_envs: 100
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.learn.crdt): Section V's values
  backbone: smollm2     # the paper uses gpt2 (124M): set dt.backbone: gpt2 where its weights are local
  n_layers: null        # all layers
  context_len: 20
  batch_size: 128
  steps: 8000           # 1000 epochs x (1000 trajectories / B = 128 -> 8 batches per epoch)
  lr: 1.0e-5
  critic_lr: 1.0e-5
  lora_rank: 16
  lora_alpha: 32
  rho: 0.005
  lam: 1.0
  gamma: 0.99
  eval_every: 800
  device: auto
studies:                # Section V studies at the paper's budgets (its sweep values are not in the text)
  seeds: [0, 1, 2, 3, 4]
  n_devices: [50, 100, 150, 200]
  d_max: [10.0, 20.0, 30.0, 40.0]
  omega_max: [0.6, 0.8, 1.0, 1.2]
  height: [60.0, 100.0, 150.0, 200.0]
  fractions: [0.1, 0.2, 0.4, 0.8, 1.0]
  lora_ranks: [0, 8, 16, 24, 32, "full"]
  context_lens: [5, 10, 20, 30, 40]
  backbone_layers: [8, 15, 30]
