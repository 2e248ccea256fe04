# cpu: Table III's system; budgets calibrated so that `make book` builds on a 2-core machine
# in under an hour from an empty cache (measured: see the reproducibility page of a build).
# Every budget below was cut to fit that hour; the paper profile has the paper's.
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
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.agents): ~1.5-2 min each on one core
  total_timesteps: 25000
  reward_scale: 50.0    # slot rewards are ~2e-3 MB/J: SB3's defaults need them x50 (training only)
  net_arch: [64, 64]    # 256 x 256 costs 3.5x per update on this CPU and learns no faster here
  features: covered_data  # + coverage x remaining data: TD3 on the raw observation stays < 0.35 MB/J
  batch_size: 256
  buffer_size: 100000
  learning_starts: 3000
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
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.crdt): ~1-2.5 min per method x seed on one core
  backbone: smollm2     # embedded SmolLM2-135M (the paper's GPT-2 weights cannot be downloaded here)
  n_layers: 2           # first 2 of 30 blocks: one LLM-CRDT step on 16 x 30 tokens takes ~0.3-0.4 s
  context_len: 10
  batch_size: 16
  steps: 300
  lr: 1.0e-3            # the paper's 1e-5 is for 1000 epochs; 300 steps at 3e-4 learned only the mean action
  lr_backbone: 3.0e-4   # the trainable backbone part (LoRA adapters; all of DT's random backbone) moves slower
  warmup_steps: 50
  critic_lr: 3.0e-4
  lora_rank: 16
  lora_alpha: 32
  lam: 1.0
  lam_mode: normalised  # slot rewards ~2e-3 MB/J make Q ~0.03: the literal -lambda Q would vanish
  eval_every: 150
studies:                # Section V studies (uavdc_core.studies), at reduced budgets on a CPU
  seeds: [0, 1]
  overrides:            # study jobs only (~110 of them); the main comparison keeps the budgets above
    evaluation.curve_episodes: 0    # the studies draw no learning curves
    behaviour.total_timesteps: 8000
    behaviour.learning_starts: 1000
    behaviour.gradient_steps: 1
    behaviour.eval_every: 4000
    dataset.n_trajectories: 30
    baselines.steps: 500
    dt.n_layers: 1                  # one SmolLM2 block: a DT evaluation episode costs ~2 s instead of ~3.5 s
    dt.batch_size: 8
    dt.steps: 120
    dt.warmup_steps: 20
  n_devices: [50, 100, 150]
  d_max: [10.0, 20.0, 30.0]
  omega_max: [0.6, 1.0, 1.2]
  height: [60.0, 100.0, 200.0]
  fractions: [0.1, 0.2, 0.4, 0.8, 1.0]
  lora_ranks: [0, 8, 16, 32, "full"]
  context_lens: [5, 10, 20]
  backbone_layers: [1, 2]           # 4 layers at K = 20 would cost 8 of the 1-layer, K = 10 jobs
