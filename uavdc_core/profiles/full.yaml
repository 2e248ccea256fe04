# full: the paper's whole grid (every sweep at its four points, five training seeds, every LoRA
# rank, context length and backbone size) at the budgets the cpu profile's budget check shows to be
# at their plateau (page 03). Every study job gets the main comparison's budgets: no overrides.
# `uavdc jobs plan --profile full` gives its size in jobs and core-hours (`--by part`: per study); it runs on a cluster with `uavdc jobs run --profile full --executor ray --address auto`; `make book` does
# not build it (README, "More than one machine").
system: {}
evaluation:
  episodes: 5           # as at cpu: a job of both profiles is one cache entry (the behaviour agents' keys hold the
                        # evaluation seeds), so full reuses every cpu job; the intervals are over training seeds
  train_seeds: [0, 1, 2, 3, 4]
  check_episodes: 200   # the budget check's own episodes (validation episodes of each training seed), as at cpu
baselines:              # BC, TD3+BC, SAC-N (uavdc_core.learn.baselines)
  steps: 2000           # BC: 512k action targets, as many as the DT family's (its score fell from 1.65 at 2.5k to 1.57 at 5k)
  batch_size: 256
  critic_hidden: 128    # narrower than the paper's 512 x 3 critics: SAC-N runs 4 of them
  critic_layers: 2
  eval_every: 1000
  log_every: 10
  td3_bc:               # at 2k steps its half-fitted critic pulls the actor to the hover corner
    steps: 20000
    eval_every: 2000
  sac_n:                 # as at cpu (it learns at no budget tried there, then diverges): one cache entry with cpu's
    steps: 4000
    eval_every: 1000
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.learn.agents). The lean backend: SAC 120k ~330, TD3 80k
                        # ~170 CPU s (AVX512+AMX; SB3's: 517-549 and 219-225). Lean, 3 seeds: SAC last 1.60 / 1.69 /
                        # 1.44 (SB3 1.76 / 1.43 / 1.56), TD3 1.13 / 1.14 / 1.04 (SB3 0.77 / 0.66 / 1.32). One update
                        # per 4 env steps instead of 2: SAC 220 CPU s, still rising at 120k (seeds 0, 1), not adopted
  backend: sb3          # kept until the DT family's budgets are checked on the lean agents' datasets: a cold
                        # build with the lean agents (48f8c84, AVX512+AMX) left DT, LLM-DT and LLM-CRDT
                        # undetermined by the budget check (seed 2 rose by 0.15-0.18 MB/J from half to full);
                        # on SB3's datasets all three were at their plateau (8154047); cpu.yaml records the
                        # recheck on AVX512+AVX512_BF16 (e3ade85's keys)
  total_timesteps: 80000  # TD3 (SB3's): its curve is flat and jumpy from 60k on (0.7-1.3 MB/J by seed)
  sac:                    # SB3's SAC (seed 0): 1.10 at 40k, 1.59 at 60k, 1.61 at 80k, 1.79 at 120k, 1.82 at 140k, 1.94 at 160k
    total_timesteps: 120000
  reward_scale: 50.0    # slot rewards are ~2e-3 MB/J: the algorithms' defaults need them x50 (training only)
  net_arch: [64, 64]    # 256 x 256 cost SB3 3.5x per update on this CPU and learned no faster here
  features: covered_data  # + coverage x remaining data: TD3 on the raw observation stays < 0.35 MB/J
  batch_size: 256
  buffer_size: 100000
  learning_starts: 3000
  train_freq: 4
  gradient_steps: 2
  gamma: 0.99
  eval_every: 10000
  eval_episodes: 5
  val_episodes: 5
  td3_sigma: 0.3
dataset:                # offline datasets (uavdc_core.pipeline.datasets): ~10-30 s of collection each
  n_trajectories: 200
  batch_envs: 50
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.learn.crdt): ~2-4 min per method x seed on one core
  backbone: smollm2     # embedded SmolLM2-135M (the paper's GPT-2 weights cannot be downloaded here)
  n_layers: 1           # first block of 30
  context_len: 10
  batch_size: 64
  steps: 3200           # DT too (1600 before): on AVX2 (AMD EPYC, fp32) DT's seed 2 still rose by 0.137 from 800 to
                        # 1600 steps; from 1600 to 3200 the check reads -0.008 +- 0.066 (per seed +0.021, -0.015,
                        # -0.031; margin 0.082): at plateau (26d5455's keys). With ema, LLM-DT seed 2 (validation
                        # seeds): 1.37 at 400, 1.45 at 800, 1.45 at 1600 steps
  ema: 0.99             # averaged weights (not in the paper): at a constant lr the last iterate jumps by up to 0.5
                        # MB/J between checkpoints (LLM-DT seed 2: 1.38 at 400, 0.93 at 800; averaged 1.37, 1.45)
  precision: auto       # bf16 where the CPU has AMX or AVX512_BF16 (an LLM-CRDT step 0.81 -> 0.46 s), else fp32:
                        # emulated bf16 runs 40-60x slower than fp32 (uavdc_core.provenance)
  compile: true         # torch.compile (Inductor) of the training forward and the critics, the eager attention kernel
                        # and a fused AdamW: a step 0.18-0.25 s -> 0.10-0.16 s (AVX512+AMX; benchmarks/bench_cost.py)
  lr: 1.0e-3            # the paper's 1e-5 is for 1000 epochs; 300 steps at 3e-4 learned only the mean action
  lr_backbone: 3.0e-4   # the trainable backbone part (LoRA adapters; all of DT's random backbone) moves slower
  warmup_steps: 50
  critic_lr: 3.0e-4
  critic_hidden: 256    # the paper's 3 layers at half its 512 width: the LLM-CRDT step costs ~1.4x the bare
                        # backbone's forward + backward, ~1.5x at 512 (benchmarks/bench_dt_train.py)
  lora_rank: 16
  lora_alpha: 32
  critic_warmup: 2000    # Monte-Carlo warm-up of the critics (not in Algorithm 2): their Q / return on held-out
                         # episodes 0.27 and 1.04 (seeds 0, 1) without it, 0.97 and 1.03 with it (validation seeds,
  critic_precision: fp32 # scripts/tune_critic.py, book/tuning/); fp32 critics: the same critic on either CPU family
  lam: 1.0               # 0.3 and 1 score as LLM-DT (lambda 0) on validation seeds; 3 collapses one seed (0.88)
  lam_mode: normalised  # slot rewards ~2e-3 MB/J make Q ~0.03: the literal -lambda Q would vanish
  eval_every: 400       # the plain DT (random backbone), averaged, seed 1: 1.48 at 400, 1.62 at 800, 1.54-1.67 to 1600
  llm_dt:               # as at cpu: at 1600 steps LLM-DT's and LLM-CRDT's seed 1 still rose by 0.12 and 0.11 MB/J
    steps: 3200         # from 800 (budget check on 200 validation episodes, AVX512+AMX); at 3200 all three are at
  llm_crdt:             # their plateau there
    steps: 3200
studies:                # Section V at the paper's points, each job at the main comparison's budgets
  seeds: [0, 1, 2, 3, 4]
  n_devices: [50, 100, 150, 200]
  d_max: [10.0, 20.0, 30.0, 40.0]
  omega_max: [0.6, 0.8, 1.0, 1.2]
  height: [60.0, 100.0, 150.0, 200.0]
  fractions: [0.1, 0.2, 0.4, 0.8, 1.0]
  lora_ranks: [0, 8, 16, 24, 32, "full"]
  context_lens: [5, 10, 20, 30]
  backbone_layers: [1, 2, 4, 8]     # SmolLM2 truncated: the embedded stand-in for the GPT-2 family
