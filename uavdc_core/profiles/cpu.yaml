# cpu: Table I's system on a 2-core machine. The main comparison (pages 02-03) and the four studies of
# the design card get the budgets their methods need to reach their plateau (each page's budget check
# tests it); the system sweeps are one-seed demonstrations at small budgets. make book prints the plan's
# core-hours and wall time before the first job (uavdc jobs plan --profile cpu).
system: {}
evaluation:
  episodes: 5
  train_seeds: [0, 1, 2]
  check_episodes: 200   # the budget check's own episodes: validation episodes of each training seed; on 5, 20
                        # or 40 of them the DT family's half -> full change per seed was mostly episode noise (tbl-p03-budget)
baselines:              # BC, TD3+BC, SAC-N (uavdc_core.learn.baselines)
  steps: 2000           # BC: 512k action targets, as many as the DT family's (its score fell from 1.65 at 2.5k to 1.57 at 5k)
  batch_size: 256
  critic_hidden: 128    # narrower than the paper's 512 x 3 critics: SAC-N runs 4 of them
  critic_layers: 2
  eval_every: 1000
  log_every: 10
  td3_bc:               # at 2k steps its half-fitted critic pulls the actor to the hover corner; a 12k
    steps: 20000        # build scored 1.551 (half 1.538) where 20k scores 1.740: it still rises after 12k
    eval_every: 2000
  sac_n:                # it does not learn at any budget tried: 0.28-0.43 from 2k to 10k steps on validation
    steps: 4000         # seeds, then diverges (0.04 at 36k-40k, Q 29 -> 323); page 03 shows why
    eval_every: 1000
behaviour:              # SAC / TD3 behaviour agents (uavdc_core.learn.agents). The lean backend: SAC 120k ~330, TD3 80k
                        # ~170 CPU s (AVX512+AMX; SB3's: 517-549 and 219-225). Lean, 3 seeds: SAC last 1.60 / 1.69 /
                        # 1.44 (SB3 1.76 / 1.43 / 1.56), TD3 1.13 / 1.14 / 1.04 (SB3 0.77 / 0.66 / 1.32). One update
                        # per 4 env steps instead of 2: SAC 220 CPU s, still rising at 120k (seeds 0, 1), not adopted
  backend: sb3          # kept until the DT family's budgets are checked on the lean agents' datasets: a cold
                        # build with the lean agents (48f8c84, AVX512+AMX) left DT, LLM-DT and LLM-CRDT
                        # undetermined by the budget check (seed 2 rose by 0.15-0.18 MB/J from half to full);
                        # on SB3's datasets all three were at their plateau (8154047). Checked again at e3ade85's
                        # keys (AVX512+AVX512_BF16, bf16, 3200 steps, 3 seeds): on the lean datasets every DT
                        # method's per-seed change lies within +-0.072 MB/J (DT -0.006 +- 0.106, LLM-DT +0.023
                        # +- 0.114, LLM-CRDT +0.024 +- 0.060: undetermined, as DT and LLM-CRDT are on SB3's),
                        # all eight methods' means inside the SB3 build's intervals; lean SAC 400-448 CPU s
                        # against SB3's 509-673, TD3 207-233 against 167-289: too small a saving for a change
                        # of every cpu key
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
dt:                     # DT / LLM-DT / LLM-CRDT (uavdc_core.learn.crdt): 418-441, 623-652 and 1023-1151 CPU s a
                        # model in a 2-worker build (AVX2, fp32, 51fe982), the last block at the state tokens only
  backbone: smollm2     # embedded SmolLM2-135M (the paper's GPT-2 weights cannot be downloaded here)
  n_layers: 1           # first block of 30
  context_len: 10
  batch_size: 64        # batch against steps, same samples (bench_cost.py, AVX512+AVX512_BF16, bf16, 1 thread): a
                        # step of 128 costs LLM-CRDT 2.09x one of 64 (0.220 / 0.105 s) and DT 1.85x (0.144 / 0.078),
                        # and the critics' warm-up doubles with it: <= 7 % fewer CPU s, so 128 x 1600 was not tried
  steps: 3200           # DT too (1600 before): on AVX2 (AMD EPYC, fp32) DT's seed 2 still rose by 0.137 from 800 to
                        # 1600 steps; from 1600 to 3200 the check reads -0.008 +- 0.066 (per seed +0.021, -0.015,
                        # -0.031; margin 0.082): at plateau (26d5455's keys). With ema, LLM-DT seed 2 (validation
                        # seeds): 1.37 at 400, 1.45 at 800, 1.45 at 1600 steps
  ema: 0.99             # averaged weights (not in the paper): at a constant lr the last iterate jumps by up to 0.5
                        # MB/J between checkpoints (LLM-DT seed 2: 1.38 at 400, 0.93 at 800; averaged 1.37, 1.45).
                        # A longer average (ema 0.999 over the last 30 % of the run, not in the code) left the
                        # AVX2 budget check as undetermined: LLM-DT +0.015 +- 0.074, DT +0.042 +- 0.272 (seed 2
                        # +0.168, +0.137 here: still rising at 1600 steps), margin 0.08 (issue 30's note)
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
  llm_dt:               # the budget check on 200 validation episodes (AVX512+AMX, 1600 steps): DT at its plateau
    steps: 3200         # (+0.008 +- 0.060, margin 0.080), but LLM-DT's and LLM-CRDT's seed 1 still rose by 0.12 and 0.11
  llm_crdt:             # MB/J from 800 to 1600 steps; from 1600 to 3200: -0.007 +- 0.022 and -0.007 +- 0.029
    steps: 3200         # compiled (dt.compile), the same check: DT +0.004 +- 0.038, LLM-DT -0.009 +- 0.058, LLM-CRDT
                        # -0.013 +- 0.055, all at plateau. Half these budgets with lr_schedule: cosine left all three
                        # undetermined (one seed rose by 0.09-0.13 in the second half; issue 30's note). On AVX2
                        # (AMD EPYC, fp32, 51fe982) the same check leaves all three undetermined: DT +0.035 +- 0.228,
                        # LLM-DT +0.025 +- 0.077, LLM-CRDT +0.041 +- 0.149 (its seed 1 +0.107, as at 99d61a5).
                        # LLM-DT at 6400 steps (AVX2, 3e3bc4a's keys): from 3200 to 6400 +0.003 +- 0.032 (per seed
                        # +0.014, -0.011, +0.007; margin 0.080), at plateau; eval 1.541, 1.619, 1.704 against 3200's
                        # 1.520, 1.604, 1.691. Not adopted until LLM-CRDT is measured at 6400 too: the critic's
                        # effect (LLM-CRDT - LLM-DT) is paired on the same budget (issue 30's note). Measured on
                        # AVX512+AVX512_BF16 (AMD EPYC, bf16, 8a8617d's keys; half checkpoints = the 3200-step models):
                        # 3200 -> 6400 LLM-DT +0.016 +- 0.029 (margin 0.081), at plateau; LLM-CRDT +0.017 +- 0.075
                        # (per seed -0.000, +0.052, -0.001; margin 0.082), still undetermined (its seed 1 +0.093 from
                        # 1600 to 3200). LLM-CRDT - LLM-DT at 6400: +0.003 +- 0.184 MB/J, at 3200 +0.049 +- 0.220.
                        # A cosine restarted at half the budget (both checkpoints annealed; tried in a throw-away
                        # clone, not in the code), 3200 steps, seeds 0-2, same family: DT -0.006 +- 0.084, LLM-DT
                        # +0.023 +- 0.036, LLM-CRDT +0.025 +- 0.077 (per seed +0.009, +0.061, +0.005): its seeds' changes
                        # spread as widely as the constant rate's; on validation episodes it scores as the constant rate
                        # does (LLM-CRDT -0.035 +- 0.105, DT +0.007 +- 0.034). Not adopted (stop 51's note)
studies:                # Section V studies (uavdc_core.pipeline.studies). The four the design card names are judged:
                        # dataset quality and quantity (page 05), the LoRA rank (07), the context length (08), with
                        # the main comparison's budgets and seeds (a point equal to the main one is its job) and each
                        # point's own budget check; the schedulers are judged on page 03's models (06) at Table I and at
                        # M = 1 RB (studies.contended_rbs), where more covered devices than RBs compete in 19.6 % of
                        # LLM-CRDT's slots against 0.1 % at M = 10 (5 seeds at 6400 steps, AVX512+AVX512_BF16, stop 51).
                        # The system sweeps of Fig. 5 and the schedulers' sweep stay demonstrations (overrides, seed 0)
                        # First whole cpu build of the studies (050e44e's keys, AVX512+AVX512_BF16, bf16): 153 jobs,
                        # 9.85 core-hours planned. Budget checks at plateau at 10 % and 40 % of the data (all three
                        # methods), DT at 20 %, LoRA r = 32; undetermined elsewhere: LLM-CRDT's seed 1 rises by
                        # 0.05-0.12 MB/J from 1600 to 3200 steps at 6 of the 8 full-data SAC points, each TD3 point's
                        # seed 0 by 0.18-0.27. So every claim of the four studies read "not tested" there. Main point,
                        # 5 seeds (same family): LLM-CRDT at 6400 steps at plateau (+0.029 +- 0.043), DT at 3200 not
                        # (+0.008 +- 0.082, margin 0.081). All three at 6400 steps on 5 seeds (page 03 at a profile YAML,
                        # 985a998's keys): at plateau, DT +0.010 +- 0.045, LLM-DT +0.026 +- 0.038, LLM-CRDT +0.029 +- 0.043;
                        # LLM-CRDT - DT -0.011 +- 0.062 MB/J (-4.4 to +3.0 %), LLM-CRDT - LLM-DT +0.047 +- 0.103. Not adopted
                        # here, for three reasons: this book's cold plan would be 17.9 core-hours; on seeds 0-2 alone
                        # LLM-CRDT's check at 6400 is still undetermined (+0.017 +- 0.075, margin 0.082); on the TD3 data
                        # (Fig. 6 b) it still rises from 3200 to 6400 on 5 seeds (+0.072 +- 0.078, margin 0.066; stop 50).
                        # On 3 seeds the check is weak: at the spread of the DT family's per-seed changes here (0.48 of
                        # the margin) it shows a model that no longer moves at its plateau 35 % of the time, 87 % on 5
                        # seeds, > 99 % on 8 (page 03, tbl-p03-check-power; stop 51's note)
  seeds: [0, 1, 2]
  demonstrations: [sweeps, schedulers]
  demonstration_seeds: [0]
  overrides:            # the demonstrations' jobs only (~60 of them); the main comparison keeps the budgets above
    evaluation.curve_episodes: 0    # the studies draw no learning curves
    behaviour.total_timesteps: 8000
    behaviour.sac.total_timesteps: 8000
    behaviour.learning_starts: 1000
    behaviour.gradient_steps: 1
    behaviour.eval_every: 4000
    dataset.n_trajectories: 30
    baselines.steps: 500
    baselines.td3_bc.steps: 500
    baselines.sac_n.steps: 500
    dt.n_layers: 1                  # one SmolLM2 block: a DT evaluation episode costs ~2 s instead of ~3.5 s
    dt.batch_size: 8
    dt.steps: 120
    dt.llm_dt.steps: 120            # the main comparison's per-method budgets would replace dt.steps
    dt.llm_crdt.steps: 120
    dt.warmup_steps: 20
    dt.compile: false               # 120 steps of batch 8 take less time than compiling them
  n_devices: [50, 150]              # two points a sweep (three for the height: its claim is a peak)
  d_max: [10.0, 30.0]
  omega_max: [0.6, 1.2]
  height: [60.0, 100.0, 200.0]
  fractions: [0.1, 0.2, 0.4, 1.0]   # the low-data claim needs two shares below 40 % (0.8: 9 models more)
  lora_ranks: [0, 8, 16, 32, "full"] # Table II's ranks but 24 (3 LLM-CRDT models more)
  context_lens: [5, 10, 20, 30]     # the saturation claim needs a point beyond 20
  backbone_layers: [1]              # the main comparison's depth: a second depth at plateau costs 4 more points
                                    # of LLM-CRDT ("larger backbones help" is not one of the four: not tested)
