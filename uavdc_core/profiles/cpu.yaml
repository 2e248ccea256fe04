# cpu: Table III's system; budgets calibrated so that `make book` builds on a 2-core machine
# in under an hour from an empty cache.
system: {}
evaluation:
  episodes: 5
  train_seeds: [0, 1, 2]
baselines:              # BC, TD3+BC, SAC-N (uavdc_core.baselines): <= ~40 s per method x seed
  steps: 2000
  batch_size: 256
  critic_hidden: 128    # narrower than the paper's 512 x 3 critics: SAC-N runs 4 of them
  critic_layers: 2
  eval_every: 250
  log_every: 10
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.agents): ~4-8 min each on 2 shared cores
  total_timesteps: 50000
  reward_scale: 50.0    # slot rewards are ~2e-3 MB/J: SB3's defaults need them x50 (training only)
  net_arch: [64, 64]    # 256 x 256 costs 3.5x per update on this CPU and learns no faster here
  features: covered_data  # + coverage x remaining data: TD3 on the raw observation stays < 0.35 MB/J
  batch_size: 256
  buffer_size: 100000
  learning_starts: 5000
  train_freq: 4
  gradient_steps: 2
  gamma: 0.99
  eval_every: 5000
  eval_episodes: 5
  val_episodes: 5
  td3_sigma: 0.3
dataset:                # offline datasets (uavdc_core.datasets): ~10-30 s of collection each
  n_trajectories: 200
  batch_envs: 50
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.crdt): ~3-4 min per method x seed on one core
  backbone: smollm2     # embedded SmolLM2-135M (the paper's GPT-2 weights cannot be downloaded here)
  n_layers: 2           # first 2 of 30 blocks: one LLM-CRDT step on 16 x 30 tokens takes ~0.3-0.4 s
  context_len: 10
  batch_size: 16
  steps: 600
  lr: 1.0e-3            # the paper's 1e-5 is for 1000 epochs; 300 steps at 3e-4 learned only the mean action
  lr_backbone: 3.0e-4   # the trainable backbone part (LoRA adapters; all of DT's random backbone) moves slower
  warmup_steps: 50
  critic_lr: 3.0e-4
  lora_rank: 16
  lora_alpha: 32
  lam: 1.0
  lam_mode: normalised  # slot rewards ~2e-3 MB/J make Q ~0.03: the literal -lambda Q would vanish
  eval_every: 200
studies:                # Section V studies (uavdc_core.studies), at reduced budgets on a CPU
  seeds: [0, 1]
  overrides:            # study jobs only; the main comparison keeps the budgets above
    behaviour.total_timesteps: 15000
    behaviour.eval_every: 5000
    dataset.n_trajectories: 50
    baselines.steps: 800
    dt.steps: 120
  n_devices: [50, 100, 150]
  d_max: [10.0, 20.0, 30.0]
  omega_max: [0.6, 1.0, 1.2]
  height: [60.0, 100.0, 200.0]
  fractions: [0.1, 0.2, 0.4, 0.8, 1.0]
  lora_ranks: [0, 8, 16, 32, "full"]
  context_lens: [5, 10, 20]
  backbone_layers: [1, 2, 4]
