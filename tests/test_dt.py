"""The decision transformer (Fig. 3), Algorithm 2 (segments, TD targets, losses, soft updates)
and Algorithm 3 (inference), on tiny datasets of the smoke system."""
from __future__ import annotations

import copy
import os
from types import SimpleNamespace

import numpy as np
import pytest
import torch
from transformers import GPT2Config, GPT2Model

from uavdc_core import HoverPlanner, RandomPolicy, load_profile
from uavdc_core.learn.backbones import apply_lora, load_backbone, smollm2_folder
from uavdc_core.learn.crdt import (DTConfig, TrainedDT, build_dt, n_step_td_targets, returns_to_go,
                                   sample_segments, train_dt)
from uavdc_core.learn.crdt.build import share_frozen
from uavdc_core.learn.crdt.learner import soft_update_trainable
from uavdc_core.pipeline.datasets import OfflineDataset
from uavdc_core.learn.dt import DecisionTransformer
from uavdc_core.sim.evaluation import evaluate, make_env, run_episode


@pytest.fixture(scope="session")
def smollm2(tmp_path_factory):
    with pytest.MonkeyPatch.context() as mp:
        if "UAVDC_CACHE" not in os.environ:
            mp.setenv("UAVDC_CACHE", str(tmp_path_factory.mktemp("uavdc-cache")))
        return smollm2_folder()


@pytest.fixture(scope="module")
def env():
    prof = load_profile("smoke")
    return make_env(prof.system, prof.evaluation.layout_seed)


def _rollout(env, policy, seed):
    return run_episode(env, policy, seed, record=False, transitions=True).transitions


@pytest.fixture(scope="module")
def dataset(env):
    """Planner episodes (they terminate: every device emptied) and random ones (truncated)."""
    eps = [_rollout(env, HoverPlanner(), s) for s in range(3)]
    eps += [_rollout(env, RandomPolicy(env.action_space, s), 100 + s) for s in range(3)]
    return OfflineDataset.from_episodes(eps, {"system": {"horizon": env.unwrapped.cfg.horizon}})


@pytest.fixture(scope="module")
def tiny_gpt2(tmp_path_factory):
    path = tmp_path_factory.mktemp("tiny-gpt2")
    torch.manual_seed(0)
    cfg = GPT2Config(n_layer=2, n_embd=32, n_head=2, n_positions=128, vocab_size=64)
    GPT2Model(cfg).save_pretrained(path)
    return str(path)


def _inputs(B, K, obs_dim, seed=0):
    g = torch.Generator().manual_seed(seed)
    return (torch.rand(B, K, generator=g), torch.rand(B, K, obs_dim, generator=g),
            torch.rand(B, K, 3, generator=g) * 2 - 1, torch.arange(K).repeat(B, 1) + 3,
            torch.ones(B, K, dtype=torch.bool))


def _left_pad(x, n, value):
    pad = torch.full((x.shape[0], n) + tuple(x.shape[2:]), value, dtype=x.dtype)
    return torch.cat([pad, x], dim=1)


def _two_block_dt(backbone, tiny_gpt2, request) -> DecisionTransformer:
    """A DT on two blocks of the named backbone with rank-4 adapters, in eval mode."""
    if backbone == "smollm2":
        request.getfixturevalue("smollm2")
    bb, info = load_backbone(tiny_gpt2 if backbone == "tiny-gpt2" else "smollm2", n_layers=2)
    torch.manual_seed(0)
    return DecisionTransformer(apply_lora(bb, 4, 8), info.hidden, obs_dim=12, horizon=40,
                               rtg_scale=2.0, info=info).eval()


@pytest.mark.parametrize("backbone", ["tiny-gpt2", "smollm2"])
def test_shapes_range_and_padding_invariance(backbone, tiny_gpt2, request):
    model = _two_block_dt(backbone, tiny_gpt2, request)
    B, K, P = 3, 5, 4
    rtg, s, a, ts, mask = _inputs(B, K, 12)
    with torch.no_grad():
        out = model(rtg, s, a, ts, mask)
        # padding with arbitrary (non-zero) contents, masked out
        padded = model(_left_pad(rtg, P, 7.0), _left_pad(s, P, 0.9), _left_pad(a, P, 0.5),
                       _left_pad(ts, P, 11), _left_pad(mask, P, False))
    assert out.shape == (B, K, 3) and padded.shape == (B, K + P, 3)
    assert out.abs().max() <= 1.0 and torch.isfinite(padded).all()
    torch.testing.assert_close(padded[:, P:], out, atol=1e-5, rtol=1e-4)
    # causality: a_i is not visible at step i, but is at step i + 1
    a2 = a.clone()
    a2[:, 2] = -a2[:, 2]
    with torch.no_grad():
        out2 = model(rtg, s, a2, ts, mask)
    torch.testing.assert_close(out2[:, :3], out[:, :3])
    assert not torch.allclose(out2[:, 3:], out[:, 3:])


def test_sliding_inference_flies_the_full_pass_actions_slot_by_slot(smollm2, monkeypatch):
    """Algorithm 3 with the one-block backbone's keys and values kept between slots
    (learn/crdt/sliding.py): over a whole run of slots, the window filling and then full, E contexts
    in lockstep, its a^_t equals the full pass's; every call after the first takes the kept keys; a
    context that did not slide is computed afresh."""
    from uavdc_core.learn.crdt import sliding as sl
    from uavdc_core.learn.crdt.control import DTController

    bb, info = load_backbone("smollm2", n_layers=1)
    torch.manual_seed(0)
    model = DecisionTransformer(apply_lora(bb, 4, 8), info.hidden, obs_dim=12, horizon=40, rtg_scale=2.0,
                                info=info).eval()
    for name, p in model.named_parameters():
        if "lora_B" in name:
            p.data.normal_(0.0, 0.05)
    assert sl.SlidingContext.applies(model)
    fast, slow = DTController(model, 4, 1.5), DTController(model, 4, 1.5)
    E = 3
    slow.keep_keys = False
    fast.begin_episodes([None] * E)
    slow.begin_episodes([None] * E)
    assert slow.sliding is None and fast.sliding is not None
    slid = []
    real = sl.slid
    monkeypatch.setattr(sl, "slid", lambda a, b: slid.append(real(a, b)) or slid[-1])
    g = torch.Generator().manual_seed(1)
    for _ in range(9):
        obs = torch.rand(E, 12, generator=g).numpy()
        a_fast, a_slow = fast.act_batch(obs), slow.act_batch(obs)
        np.testing.assert_allclose(a_fast, a_slow, atol=2e-6, rtol=1e-5)
        rewards = torch.rand(E, generator=g).numpy() * 0.1
        fast.observe_batch(rewards)
        slow.observe_batch(rewards)
    assert slid == [True] * 8               # the first call of the episodes has nothing kept
    fast.actions[:, 1] += 0.5                # a context changed other than by a slide
    obs = torch.rand(E, 12, generator=g).numpy()
    kept = fast.sliding.held
    fast.sliding.held = {**kept, "k": torch.zeros_like(kept["k"]), "v": torch.zeros_like(kept["v"])}
    slow.actions[:, 1] += 0.5
    np.testing.assert_allclose(fast.act_batch(obs), slow.act_batch(obs), atol=2e-6, rtol=1e-5)
    assert slid[-1] is False
    with pytest.raises(ValueError, match="one-block Llama"):
        sl.SlidingContext(_two_block_dt("smollm2", None, SimpleNamespace(getfixturevalue=lambda n: None)))


@pytest.mark.parametrize("backbone", ["tiny-gpt2", "smollm2"])
def test_last_action_is_the_full_forward_at_the_last_step(backbone, tiny_gpt2, request):
    """The target DT's a^_t (Algorithm 2, line 9) comes from DecisionTransformer.last_action; for
    SmolLM2 its last block runs at one token only, yet it must equal the full pass at step t, with
    trained adapters and rows padded by different amounts."""
    model = _two_block_dt(backbone, tiny_gpt2, request)
    for name, p in model.named_parameters():
        if "lora_B" in name:  # zero at initialisation: give the adapters something to do
            p.data.normal_(0.0, 0.05)
    rtg, s, a, ts, mask = _inputs(4, 6, 12)
    mask[0, :5] = False   # one real step
    mask[1, :2] = False
    with torch.no_grad():
        full = model(rtg, s, a, ts, mask)[:, -1]
        last = model.last_action(rtg, s, a, ts, mask)
    assert last.shape == (4, 3)
    torch.testing.assert_close(last, full, atol=1e-5, rtol=1e-4)


@pytest.mark.parametrize("backbone", ["tiny-gpt2", "smollm2"])
def test_state_token_outputs_are_the_full_pass(backbone, tiny_gpt2, request):
    """The DT reads the backbone at its state tokens only (backbones.hidden_at: for SmolLM2 the last
    block runs at those K rows); its actions and every gradient must equal those of the backbone's
    whole pass read at the same tokens, with trained adapters and padded rows (in eval mode: GPT-2's
    dropout would draw differently in the two passes)."""
    model = _two_block_dt(backbone, tiny_gpt2, request)
    for name, p in model.named_parameters():
        if "lora_B" in name:
            p.data.normal_(0.0, 0.05)
    rtg, s, a, ts, mask = _inputs(4, 6, 12)
    mask[0, :5] = False
    mask[1, :2] = False

    def reference():
        tokens, tok_mask, pos = model.tokens(rtg, s, a, ts, mask)
        out = model.transformer(inputs_embeds=tokens, attention_mask=tok_mask, position_ids=pos).last_hidden_state
        return torch.tanh(model.predict_action(out.reshape(4, 6, 3, -1)[:, :, 1]))

    weights = torch.randn(4, 6, 3, generator=torch.Generator().manual_seed(1)) * mask[..., None]
    trained = [p for p in model.parameters() if p.requires_grad]
    grads = []
    for actions in (model(rtg, s, a, ts, mask), reference()):
        grads.append(torch.autograd.grad((actions * weights).sum(), trained))
        if len(grads) == 1:
            first = actions.detach()
    torch.testing.assert_close(first[mask], actions.detach()[mask], atol=1e-6, rtol=1e-5)
    assert torch.isfinite(first).all()  # padded rows too: they see no token, yet stay finite
    for ours, full in zip(*grads):
        torch.testing.assert_close(ours, full, atol=1e-6, rtol=1e-4)


def test_sample_segments(dataset):
    rtg = returns_to_go(dataset)
    first = dataset.episode_slice(0)
    np.testing.assert_allclose(rtg[first][0], dataset.returns[0], rtol=1e-5)
    K = 8
    seg = sample_segments(dataset, rtg, 64, K, np.random.default_rng(0))
    assert seg["states"].shape == (64, K, dataset.obs_dim) and seg["mask"].shape == (64, K)
    assert seg["mask"][:, -1].all()                                 # t_e is always real
    assert (np.diff(seg["mask"].astype(int), axis=1) >= 0).all()    # padding only on the left
    assert (~seg["mask"][:, 0]).any()                               # some windows start early
    assert (seg["states"][~seg["mask"]] == 0).all() and (seg["rewards"][~seg["mask"]] == 0).all()
    ts = seg["timesteps"]
    assert (np.diff(ts, axis=1)[seg["mask"][:, 1:] & seg["mask"][:, :-1]] == 1).all()
    # each real step is the dataset row of that episode and slot
    for b in range(8):
        real = seg["mask"][b]
        obs = seg["states"][b, real]
        match = [np.flatnonzero((dataset.observations == o).all(1)) for o in obs]
        assert all(m.size for m in match)
        np.testing.assert_allclose(seg["returns_to_go"][b, real], rtg[[m[0] for m in match]])


def test_n_step_td_targets_by_hand():
    gamma, q = 0.5, torch.tensor([10.0, 10.0, 10.0])
    rewards = torch.tensor([[1.0, 2.0, 3.0, 4.0]] * 3)
    terminals = torch.zeros(3, 4, dtype=torch.bool)
    terminals[1, 1] = True                       # episode 1 ends after step 1
    mask = torch.ones(3, 4, dtype=torch.bool)
    mask[2, 0] = False                           # window 2 is left-padded by one step
    rewards[2, 0] = 0.0
    targets, valid = n_step_td_targets(rewards, terminals, mask, q, gamma)
    # Q^_i = sum_{j=i}^{t-1} gamma^{j-i} r_j + gamma^{t-i} Q'(s_t, a^_t), t = 3
    expected0 = [1 + 0.5 * 2 + 0.25 * 3 + 0.125 * 10, 2 + 0.5 * 3 + 0.25 * 10, 3 + 0.5 * 10]
    torch.testing.assert_close(targets[0], torch.tensor(expected0))
    # an episode end at step 1: no bootstrap beyond it, the sum stops at r_1
    torch.testing.assert_close(targets[1], torch.tensor([1 + 0.5 * 2, 2.0, 3 + 0.5 * 10]))
    assert valid.shape == (3, 3) and valid[:2].all() and valid[2].tolist() == [False, True, True]


def test_soft_update_of_the_target_dt(tiny_gpt2):
    cfg = DTConfig(backbone=tiny_gpt2, lora_rank=2, lora_alpha=4)
    model = build_dt("llm_crdt", cfg, 12, 3, 40, 1.0)
    target = copy.deepcopy(model).requires_grad_(False)
    share_frozen(target, model)
    frozen = [(t, s) for t, s in zip(target.parameters(), model.parameters()) if not s.requires_grad]
    assert frozen and all(t.data_ptr() == s.data_ptr() for t, s in frozen)
    before = [t.clone() for t in target.parameters()]
    with torch.no_grad():
        for p in model.parameters():
            if p.requires_grad:
                p.add_(1.0)
    soft_update_trainable(target, model, 0.1)
    for b, t, s in zip(before, target.parameters(), model.parameters()):
        torch.testing.assert_close(t, 0.1 * s + 0.9 * b if s.requires_grad else s)


def test_invalid_method_and_config(dataset):
    with pytest.raises(ValueError, match="method"):
        train_dt("ppo", dataset, DTConfig(steps=1))
    for bad, field in (({"lora_rank": -1}, "lora_rank"), ({"lora_rank": "half"}, "lora_rank"),
                       ({"lam_mode": "x"}, "lam_mode"), ({"context_len": 0}, "context_len"),
                       ({"rho": 0.0}, "rho"), ({"lr": -1.0}, "lr"), ({"n_layers": 0}, "n_layers")):
        with pytest.raises(ValueError, match=field):
            DTConfig(**bad)
    for name in ("smoke", "cpu", "paper"):
        assert isinstance(load_profile(name).section("dt", DTConfig), DTConfig)
    paper = load_profile("paper").section("dt", DTConfig)
    assert (paper.context_len, paper.lora_rank, paper.lora_alpha, paper.batch_size) == (20, 16, 32, 128)
    assert (paper.rho, paper.lam, paper.lr) == (0.005, 1.0, 1e-5)


def test_dt_trains_every_weight_of_a_random_backbone(dataset, tiny_gpt2):
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=16, steps=60, lr=3e-3, device="cpu")
    trained = train_dt("dt", dataset, cfg, seed=0)
    info = trained.backbone_info
    assert not info.pretrained and trained.n_trainable == trained.n_total and trained.critics is None
    loss = trained.log["losses/action_mse"]
    assert np.mean(loss[-10:]) < 0.7 * np.mean(loss[:5])
    assert np.isnan(trained.log["losses/critic"]).all()


def test_llm_crdt_smoke_training_inference_and_reload(dataset, env, smollm2, tmp_path):
    cfg = DTConfig(n_layers=1, context_len=5, batch_size=8, steps=40, lr=1e-3, critic_lr=1e-3,
                   eval_every=20, device="cpu")
    curve_calls = []

    def eval_fn(controller):
        curve_calls.append(1)
        return run_episode(env, controller, seed=1_000_000, record=False).episode_return

    trained = train_dt("llm_crdt", dataset, cfg, seed=0, eval_fn=eval_fn)
    log = trained.log
    assert len(log["step"]) == 40 and [s for s, _ in trained.curve] == [20, 40] and len(curve_calls) == 2
    assert np.mean(log["losses/dt"][-10:]) < 0.8 * np.mean(log["losses/dt"][:5])
    for key in ("losses/critic", "losses/q_term", "q/mean", "q/std"):
        assert np.isfinite(log[key]).all()
    np.testing.assert_allclose(log["losses/q_term"], -np.asarray(log["q/mean"]), rtol=1e-4, atol=1e-6)
    assert trained.backbone_info.n_layers == 1 and trained.backbone_info.pretrained
    assert 0 < trained.n_trainable < trained.n_total
    assert trained.default_target_return == pytest.approx(dataset.returns.max())

    # Algorithm 3 through the shared evaluation protocol; horizon 40 > K, so t < K is padded.
    ctrl = trained.controller()
    result = run_episode(env, ctrl, seed=1_000_001, record=False)
    assert result.length >= 1
    obs, _ = env.reset(seed=5)
    ctrl.begin_episode(env)
    a0 = ctrl.act(obs)
    assert a0.shape == (3,) and a0.dtype == np.float32 and np.abs(a0).max() <= 1.0
    assert int(ctrl.mask.sum()) == 1
    with torch.no_grad():  # the padded first step equals an unpadded context of one step
        ref = trained.model(torch.tensor([[trained.default_target_return]]),
                            torch.as_tensor(obs, dtype=torch.float32)[None, None],
                            torch.zeros(1, 1, 3), torch.zeros(1, 1, dtype=torch.long),
                            torch.ones(1, 1, dtype=torch.bool))[0, -1]
    np.testing.assert_allclose(a0, ref.numpy(), atol=1e-5)
    ctrl.observe(0.25)
    assert ctrl.R == pytest.approx(trained.default_target_return - 0.25)

    # save / load: only trainable tensors are stored; the rebuilt controller acts identically.
    folder = trained.save(tmp_path / "run")
    from safetensors.torch import load_file
    stored = load_file(str(folder / "dt.safetensors"))
    assert all(("lora_" in k) or k.startswith(("embed_", "predict_")) for k in stored)
    again = TrainedDT.load(folder, device="cpu")
    assert again.log == trained.log and again.curve == trained.curve
    r1 = run_episode(env, trained.controller(), seed=7, record=False).rewards
    r2 = run_episode(env, again.controller(), seed=7, record=False).rewards
    np.testing.assert_allclose(r1, r2)

    # Several episodes in lockstep (one batched forward per slot) return what one at a time does.
    seeds = [11, 12, 13]
    one_by_one = [run_episode(env, trained.controller(), seed=s, record=False).episode_return for s in seeds]
    np.testing.assert_allclose(evaluate(trained.controller(), env, seeds), one_by_one, rtol=1e-6)

    # The critic evidence of page 03 on the trained critics: finite, and the scale is Q over G.
    from uavdc_core.pipeline import critic
    ev = critic.critic_evidence(trained, dataset, n_segments=64)
    assert ev["q_over_return"] == pytest.approx(ev["q_mean"] / ev["return_mean"])
    assert np.isfinite([ev["q_mean"], ev["return_mean"], ev["pull"]]).all() and 0 <= ev["pull_positive_share"] <= 1
    trend = critic.critic_trend(trained.log, ev["return_mean"])
    assert trend["q_mean_full"] == pytest.approx(np.mean(log["q/mean"][-4:]))       # the last tenth of 40 steps
    assert trend["q_mean_half"] == pytest.approx(np.mean(log["q/mean"][16:20]))
    with pytest.raises(ValueError, match="no critics"):
        critic.critic_evidence(train_dt("llm_dt", dataset, cfg.replace(steps=2, eval_every=0)), dataset)


def test_discounted_returns_by_hand():
    from uavdc_core.pipeline.critic import discounted_returns
    eps = [{"observations": np.zeros((3, 2)), "actions": np.zeros((2, 3)), "rewards": np.array([1.0, 2.0]),
            "terminations": np.array([False, True]), "truncations": np.zeros(2, bool)},
           {"observations": np.zeros((2, 2)), "actions": np.zeros((1, 3)), "rewards": np.array([4.0]),
            "terminations": np.zeros(1, bool), "truncations": np.ones(1, bool)}]
    g = discounted_returns(OfflineDataset.from_episodes(eps), 0.5)
    np.testing.assert_allclose(g, [1.0 + 0.5 * 2.0, 2.0, 4.0])   # never across an episode's end


def _trainable(trained):
    return {n: p.detach().clone() for n, p in trained.model.named_parameters() if p.requires_grad}


def test_llm_crdt_at_lambda_zero_is_llm_dt_exactly(dataset, tiny_gpt2):
    """Same seed, same segments: with lambda = 0 the critics train beside the DT without touching it,
    so LLM-CRDT - LLM-DT measures the critic and nothing else. A nonzero lambda does move the DT."""
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=12, lr=3e-3, critic_lr=1e-3,
                   lam_mode="normalised", device="cpu")
    llm_dt = _trainable(train_dt("llm_dt", dataset, cfg, seed=3))
    departures = {"critic_warmup": 5, "critic_updates": 2, "critic_cql": 0.5, "n_critics": 3}  # leave the DT
    crdt0 = train_dt("llm_crdt", dataset, cfg.replace(lam=0.0, **departures), seed=3)
    assert crdt0.critics is not None and np.isfinite(crdt0.log["losses/critic"]).all()
    assert set(llm_dt) == set(_trainable(crdt0))
    for name, p in _trainable(crdt0).items():
        assert torch.equal(p, llm_dt[name]), name
    crdt1 = _trainable(train_dt("llm_crdt", dataset, cfg.replace(lam=1.0), seed=3))
    assert any(not torch.equal(p, llm_dt[n]) for n, p in crdt1.items())


def test_weight_average_leaves_training_alone_and_is_what_is_saved(dataset, tiny_gpt2, tmp_path):
    """dt.ema averages the weights without touching the training path (same losses, step for step);
    the saved model and its half-budget checkpoint hold the average, which an independent running
    average of the last iterates reproduces, and the curve scores the average."""
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=12, lr=3e-3, device="cpu")
    iterates = []

    def keep(ctrl):  # the weights the curve evaluates
        iterates.append({n: p.detach().clone() for n, p in ctrl.model.named_parameters() if p.requires_grad})
        return 0.0

    raw = train_dt("dt", dataset, cfg.replace(eval_every=1), seed=2, eval_fn=keep)
    path = [dict(w) for w in iterates[:-1]] + [_trainable(raw)]  # the last iterate of every step
    iterates.clear()
    avg = train_dt("dt", dataset, cfg.replace(ema=0.9, eval_every=1), seed=2, eval_fn=keep)
    assert avg.log["losses/dt"] == raw.log["losses/dt"]
    start = build_dt("dt", cfg, dataset.obs_dim, dataset.act_dim, raw.horizon, raw.rtg_scale, 2)
    expected = {n: p.detach().clone() for n, p in start.named_parameters() if p.requires_grad}
    for t, w in enumerate(path, start=1):
        decay = min(0.9, (1 + t) / (10 + t))
        for n in expected:
            expected[n] = decay * expected[n] + (1 - decay) * w[n]
        if t == 6:
            half = {n: p.clone() for n, p in expected.items()}
        for n in expected:  # what the curve saw at step t is the average, not the iterate
            assert torch.allclose(iterates[t - 1][n], expected[n], atol=1e-6), (t, n)
    final = _trainable(avg)
    assert any(not torch.allclose(final[n], path[-1][n], atol=1e-4) for n in final)
    for n in final:
        assert torch.allclose(final[n], expected[n], atol=1e-6), n
    for n in avg.half_state:
        assert torch.allclose(avg.half_state[n], half[n], atol=1e-6), n
    avg.save(tmp_path / "m")
    for ckpt, want in (("last", expected), ("half", half)):
        loaded = _trainable(TrainedDT.load(tmp_path / "m", checkpoint=ckpt))
        for n in want:
            assert torch.allclose(loaded[n], want[n], atol=1e-6), (ckpt, n)


def test_critic_warmup_fits_the_data_returns_and_q_keeps_its_units(dataset, tiny_gpt2):
    """The warm-up regresses both critics onto G(s, a) of the data (their loss falls), the target
    critics start from them, and the critics' reward scale never shows in a reported Q."""
    from uavdc_core.learn.crdt import WARMUP_KEY, CRDTLearner, discounted_returns
    base = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=16, steps=1, critic_lr=3e-3,
                    critic_warmup=300, critic_precision="fp32", device="cpu")
    g = torch.as_tensor(discounted_returns(dataset, base.gamma), dtype=torch.float32)
    s, a = torch.as_tensor(dataset.observations), torch.as_tensor(dataset.actions)
    fits = {}
    for c in (1.0, 100.0):
        cfg = base.replace(critic_reward_scale=c)
        learner = CRDTLearner("llm_crdt", cfg, dataset.obs_dim, dataset.act_dim, 40, 1.0, seed=0)
        with torch.no_grad():
            before = float(((learner.q1(s, a) - g) ** 2).mean())
        losses = learner.warm_up_critics(dataset, np.random.default_rng(0))
        with torch.no_grad():
            q = learner.q1(s, a)
            fits[c] = float(((q - g) ** 2).mean())
            for t, o in zip(learner.target_critics.parameters(), learner.critics.parameters()):
                assert torch.equal(t, o)
        assert len(losses) == 300 and np.mean(losses[-20:]) < 0.2 * np.mean(losses[:20])
        assert fits[c] < 0.2 * before, (c, fits[c], before)
    assert fits[100.0] < float(g.var())  # in the rewards' units, better than the mean
    trained = train_dt("llm_crdt", dataset, base.replace(critic_warmup=3), seed=0)
    assert len(trained.log[WARMUP_KEY]) == 3 and len(trained.log["step"]) == 1
    with pytest.raises(ValueError, match="critic_precision"):
        DTConfig(critic_precision="bf17")


def test_q_guided_inference_picks_the_candidate_the_critics_value_most(dataset, env, tiny_gpt2):
    from uavdc_core.learn.crdt import QGuidedController
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=20, lr=3e-3, critic_lr=1e-3,
                   critic_warmup=20, lam_mode="normalised", device="cpu")
    trained = train_dt("llm_crdt", dataset, cfg, seed=0)
    # one factor, 1: Algorithm 3 exactly
    plain = run_episode(env, trained.controller(), seed=9, record=False).rewards
    one = run_episode(env, QGuidedController(trained, factors=(1.0,)), seed=9, record=False).rewards
    np.testing.assert_array_equal(plain, one)
    # several: the flown action is the candidate of the largest min-Q, here at the first step
    ctrl = QGuidedController(trained, factors=(0.5, 1.0, 2.0))
    obs, _ = env.reset(seed=9)
    ctrl.begin_episode(env)
    a = torch.as_tensor(ctrl.act(obs))
    s = torch.as_tensor(obs, dtype=torch.float32)[None]
    with torch.no_grad():
        cands = [ctrl.actions_for(ctrl.rtg * f)[0].clamp(-1, 1) for f in (0.5, 1.0, 2.0)]
        q = [float(trained.critics(s, c[None]).min(dim=0).values) for c in cands]
    np.testing.assert_allclose(a.numpy(), cands[int(np.argmax(q))].numpy(), atol=1e-6)
    with pytest.raises(ValueError, match="needs critics"):
        QGuidedController(train_dt("llm_dt", dataset, cfg.replace(steps=1), seed=0))
    with pytest.raises(ValueError, match="factors"):
        QGuidedController(trained, factors=(0.0, 1.0))


def test_the_candidate_recorder_flies_q_guided_inference_and_measures_its_candidates(dataset, env, tiny_gpt2):
    """Page 03's probe of why Q-guided inference flies as Algorithm 3: it flies Q-guided inference itself;
    one ask (1) has no spread and never another pick; with three asks its first slot's spread is the
    largest component distance from the factor-1 candidate and its pick the critics' argmax."""
    from uavdc_core.learn.crdt import QGuidedController
    from uavdc_core.pipeline.q_candidates import CandidateRecorder
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=20, lr=3e-3, critic_lr=1e-3,
                   critic_warmup=20, lam_mode="normalised", device="cpu")
    trained = train_dt("llm_crdt", dataset, cfg, seed=0)
    factors = (0.5, 1.0, 2.0)
    flown = run_episode(env, QGuidedController(trained, factors=factors), seed=9, record=False).rewards
    rec = CandidateRecorder(trained, factors=factors)
    np.testing.assert_array_equal(run_episode(env, rec, seed=9, record=False).rewards, flown)
    s = rec.summary()
    assert s["slots"] == len(flown) and abs(sum(s["pick_shares"]) - 1) < 1e-12
    assert s["other_pick_share"] == pytest.approx(1 - s["pick_shares"][1])
    first = CandidateRecorder(trained, factors=factors)
    obs, _ = env.reset(seed=9)
    first.begin_episode(env)
    first.act(obs)
    with torch.no_grad():
        cands = torch.stack([first.actions_for(first.rtg * f)[0] for f in factors])
        q = trained.critics(torch.as_tensor(obs, dtype=torch.float32).expand(3, -1), cands.clamp(-1, 1)).min(dim=0).values
    assert first.spreads[0][0] == pytest.approx(float((cands - cands[1]).abs().max()), abs=1e-6)
    assert first.spreads[0][0] > 0
    assert first.picks[0][0] == int(q.argmax())
    one = CandidateRecorder(trained, factors=(1.0,))
    run_episode(env, one, seed=9, record=False)
    assert one.summary()["max_spread"] == 0 and one.summary()["other_pick_share"] == 0
    with pytest.raises(ValueError, match="factors must contain 1"):
        CandidateRecorder(trained, factors=(0.5, 2.0))


def test_the_critic_greedy_probe_flies_the_critics_choice_around_its_base(dataset, env, tiny_gpt2):
    """Issue 33's probe: spread 0 flies the base itself (the DT: Algorithm 3 exactly); a spread flies the
    candidate of the largest min-Q, one of them the base's action; the DT's context records the action
    flown; a behaviour agent (predict) can be the base; bad spreads and counts name what is allowed."""
    from uavdc_core.learn.crdt import UNIFORM, CriticGreedyController
    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=20, lr=3e-3, critic_lr=1e-3,
                   critic_warmup=20, lam_mode="normalised", device="cpu")
    trained = train_dt("llm_crdt", dataset, cfg, seed=0)
    plain = run_episode(env, trained.controller(), seed=9, record=False).rewards
    same = evaluate(CriticGreedyController(trained, trained.controller(), 0.0), env, [9])
    np.testing.assert_allclose(same, [plain.sum()], rtol=1e-12)

    class Hover:  # a behaviour policy with SB3's predict
        def predict(self, obs, deterministic=True):
            return np.zeros((len(obs), 3), np.float32), None

    obs, _ = env.reset(seed=9)
    s = torch.as_tensor(obs, dtype=torch.float32)[None]
    for spread in (0.1, UNIFORM):
        ctrl = CriticGreedyController(trained, Hover(), spread, n_candidates=16, seed=3)
        a = ctrl.act_batch(obs[None])[0]
        rng = np.random.default_rng(3)  # the candidates it drew
        cands = (rng.uniform(-1, 1, (16, 3)) if spread == UNIFORM else np.clip(0.1 * rng.standard_normal((16, 3)), -1, 1))
        if spread != UNIFORM:
            cands[0] = 0.0
        with torch.no_grad():
            q = trained.critics(s.repeat(16, 1), torch.as_tensor(cands, dtype=torch.float32)).min(dim=0).values
        np.testing.assert_allclose(a, cands[int(q.argmax())], atol=1e-6)
    dt = trained.controller()
    ctrl = CriticGreedyController(trained, dt, 0.3, n_candidates=8, seed=1)
    ctrl.begin_episodes([env])
    a = ctrl.act_batch(obs[None])
    np.testing.assert_allclose(dt.actions[0, -1].numpy(), a[0], atol=1e-6)
    with pytest.raises(ValueError, match="spread must be a number >= 0 or 'uniform'"):
        CriticGreedyController(trained, Hover(), -0.1)
    with pytest.raises(ValueError, match="n_candidates must be an integer >= 1"):
        CriticGreedyController(trained, Hover(), 0.1, n_candidates=0)
    with pytest.raises(ValueError, match="need critics"):
        CriticGreedyController(train_dt("llm_dt", dataset, cfg.replace(steps=1), seed=0), Hover(), 0.1)


def test_frozen_restores_each_parameters_flag_even_when_the_block_raises():
    from uavdc_core.learn.torch_support import frozen
    net = torch.nn.Sequential(torch.nn.Linear(2, 2), torch.nn.Linear(2, 1))
    net[1].bias.requires_grad_(False)
    with pytest.raises(RuntimeError):
        with frozen(net):
            assert not any(p.requires_grad for p in net.parameters())
            raise RuntimeError("inside")
    assert [p.requires_grad for p in net.parameters()] == [True, True, True, False]


def test_a_missing_cuda_device_is_an_error_naming_the_field(monkeypatch):
    from uavdc_core.learn.torch_support import resolve_device
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto", "dt.device").type == "cpu"
    with pytest.raises(ValueError, match="dt.device is 'cuda' but no CUDA device"):
        resolve_device("cuda", "dt.device")


def test_a_callback_sees_every_step_and_changes_nothing(dataset, tiny_gpt2):
    from uavdc_core.learn.crdt import Callback
    cfg = DTConfig(backbone=tiny_gpt2, steps=6, batch_size=4, context_len=3, device="cpu", lr=1e-3)

    class Steps(Callback):
        seen: list = []

        def on_step(self, run, step):
            self.seen.append((step, run.log["losses/dt"][-1]))

    plain = train_dt("llm_crdt", dataset, cfg, seed=1)
    hooked = train_dt("llm_crdt", dataset, cfg, seed=1, callbacks=[Steps()])
    assert [s for s, _ in Steps.seen] == list(range(1, 7))
    assert [v for _, v in Steps.seen] == hooked.log["losses/dt"] == plain.log["losses/dt"]
    for (n, a), (_, b) in zip(plain.model.named_parameters(), hooked.model.named_parameters()):
        assert torch.equal(a, b), n


def test_a_compiled_learner_trains_as_the_eager_one_and_saves_the_same_model(dataset, tmp_path):
    """dt.compile: the DT's training forward and the critics run through torch.compile. The floats
    round differently, but the run is the same run: the losses step for step agree to float noise,
    the saved model has the eager one's tensors by name, and it reloads and flies. (The backbone has
    no dropout, as SmolLM2 has none: compiled dropout draws its masks from Inductor's own stream.)"""
    torch.manual_seed(0)
    GPT2Model(GPT2Config(n_layer=2, n_embd=32, n_head=2, n_positions=128, vocab_size=64, resid_pdrop=0.0,
                         embd_pdrop=0.0, attn_pdrop=0.0)).save_pretrained(tmp_path / "gpt2")
    cfg = DTConfig(backbone=str(tmp_path / "gpt2"), context_len=4, batch_size=8, steps=6, lr=3e-3, critic_lr=1e-3,
                   critic_warmup=3, lam_mode="normalised", device="cpu")
    eager = train_dt("llm_crdt", dataset, cfg, seed=5)
    fast = train_dt("llm_crdt", dataset, cfg.replace(compile=True), seed=5)
    assert fast.model._compiled_call_impl is not None and eager.model._compiled_call_impl is None
    assert all(c._compiled_call_impl is not None for c in fast.critics.critics)
    for key in ("losses/dt", "losses/critic", "q/mean"):
        np.testing.assert_allclose(fast.log[key], eager.log[key], rtol=1e-3, atol=1e-6, err_msg=key)
    assert set(_trainable(fast)) == set(_trainable(eager))
    fast.save(tmp_path / "compiled")
    back = TrainedDT.load(tmp_path / "compiled")
    for name, p in _trainable(back).items():
        assert torch.equal(p, _trainable(fast)[name]), name
    env = make_env(load_profile("smoke").system, 0)
    assert np.isfinite(evaluate(back.controller(), env, [0])).all()


def test_the_compiled_target_dt_follows_its_soft_updates(dataset, tmp_path):
    """LLM-CRDT's target DT (line 7) runs compiled too; its parameters stay graph inputs, so after a
    soft update (rho = 1: the target becomes the DT) the compiled pass gives the DT's own action."""
    from uavdc_core.learn.crdt import CRDTLearner

    torch.manual_seed(0)
    GPT2Model(GPT2Config(n_layer=1, n_embd=32, n_head=2, n_positions=128, vocab_size=64, resid_pdrop=0.0,
                         embd_pdrop=0.0, attn_pdrop=0.0)).save_pretrained(tmp_path / "gpt2")
    cfg = DTConfig(backbone=str(tmp_path / "gpt2"), context_len=4, batch_size=8, steps=2, critic_warmup=0,
                   device="cpu", compile=True)
    learner = CRDTLearner("llm_crdt", cfg, dataset.observations.shape[1], 3, 30, 1.0, seed=0)
    b = learner.batch(sample_segments(dataset, returns_to_go(dataset), 8, 4, np.random.default_rng(0)))
    with torch.no_grad():
        before = learner.target_dt.last_action(*learner.inputs(b))
        for p in learner.model.parameters():
            if p.requires_grad:
                p.add_(0.5 * torch.randn_like(p))
        soft_update_trainable(learner.target_dt, learner.model, 1.0)
        after = learner.target_dt.last_action(*learner.inputs(b))
        own = learner.model(*learner.inputs(b))[:, -1]
    assert not torch.allclose(after, before, atol=1e-3)
    torch.testing.assert_close(after, own, rtol=1e-4, atol=1e-5)


def test_the_cosine_schedule_warms_up_then_decays_to_lr_final_at_the_last_step():
    from uavdc_core.learn.crdt.learner import lr_factor
    const = DTConfig(steps=100, warmup_steps=10)
    assert [lr_factor(const, s) for s in (0, 4, 9, 50, 99)] == [0.1, 0.5, 1.0, 1.0, 1.0]
    cos = const.replace(lr_schedule="cosine", lr_final=0.2)
    f = [lr_factor(cos, s) for s in range(100)]
    assert f[:10] == [lr_factor(const, s) for s in range(10)]        # the same warm-up
    assert f[10] == 1.0 and f[99] == pytest.approx(0.2) and f[-1] == min(f[10:])
    assert all(a >= b for a, b in zip(f[10:], f[11:]))                 # decays, never rises
    assert f[10 + 89 // 2] == pytest.approx(0.2 + 0.8 * 0.5 * (1 + np.cos(np.pi * 44 / 89)))
    with pytest.raises(ValueError, match="lr_schedule"):
        DTConfig(lr_schedule="linear")


def test_the_log_gives_each_term_of_eq_25s_pull_on_the_dts_actions(dataset, tiny_gpt2):
    """grad/dt and grad/q_term are the norms of dL_DT/da^ and of the critic term's gradient, each as
    autograd gives it alone; NaN where nothing pulls (LLM-DT, or lambda = 0)."""
    from uavdc_core.learn.crdt import CRDTLearner, masked_mean

    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=2, critic_warmup=0, lam=2.0,
                   lam_mode="normalised", device="cpu")
    learner = CRDTLearner("llm_crdt", cfg, dataset.obs_dim, dataset.act_dim, 40, 1.0, seed=0)
    b = learner.batch(sample_segments(dataset, returns_to_go(dataset), 8, 4, np.random.default_rng(0)))
    with torch.no_grad():
        start = learner.dt_actions(b)
    refs = []
    for term in ("dt", "q"):
        a = start.clone().requires_grad_(True)
        loss = (masked_mean(((a - b["actions"]) ** 2).sum(-1), b["mask"]) if term == "dt"
                else learner.critic_term(b, a)[0])
        refs.append(torch.autograd.grad(loss, a)[0].norm().item())
    row = learner.dt_update(b, start.clone().requires_grad_(True))
    assert row["grad/dt"] == pytest.approx(refs[0], rel=1e-5) and row["grad/q_term"] == pytest.approx(refs[1], rel=1e-4)
    assert refs[1] > 0
    for method, lam in (("llm_dt", 1.0), ("llm_crdt", 0.0)):
        log = train_dt(method, dataset, cfg.replace(lam=lam, steps=2), seed=0).log
        assert np.isnan(log["grad/dt"]).all() and np.isnan(log["grad/q_term"]).all(), method


def test_an_ensemble_of_n_critics_bootstraps_from_the_minimum_of_all(dataset, tiny_gpt2):
    """Departure ``n_critics`` (issue 33): eq. (23)'s target reads the minimum over every critic of
    the ensemble, not over the first two; fewer than two is an error naming the field."""
    from uavdc_core.learn.crdt import CRDTLearner

    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=8, steps=2, critic_warmup=0, n_critics=5,
                   critic_hidden=16, critic_layers=2, device="cpu")
    learner = CRDTLearner("llm_crdt", cfg, dataset.obs_dim, dataset.act_dim, 40, 1.0, seed=0)
    assert len(learner.critics.critics) == len(learner.target_critics.critics) == 5
    b = learner.batch(sample_segments(dataset, returns_to_go(dataset), 8, 4, np.random.default_rng(0)))
    td, mask = learner.td_targets(b)
    with torch.no_grad():
        a_t = learner.target_dt.last_action(*learner.inputs(b)).float()
        q = learner.target_critics(b["states"][:, -1], a_t)                                   # (5, B)
    for boot, same in ((q.min(dim=0).values, True), (q[:2].min(dim=0).values, False)):
        ref, _ = n_step_td_targets(b["rewards"], b["terminals"], b["mask"], boot, cfg.gamma)
        assert torch.allclose(td[mask], ref[mask]) is same
    with pytest.raises(ValueError, match="n_critics"):
        DTConfig(n_critics=1)


def test_the_conservative_penalty_lowers_q_away_from_the_datas_actions(dataset, tiny_gpt2):
    """Departure ``critic_cql`` (CQL(H)): the same critic steps on the same segments leave the
    critics ranking the data's actions further above uniform ones than eq. (24) alone does."""
    from uavdc_core.learn.crdt import CRDTLearner

    cfg = DTConfig(backbone=tiny_gpt2, context_len=4, batch_size=16, steps=2, critic_warmup=0, critic_lr=3e-3,
                   critic_hidden=32, critic_layers=2, device="cpu")
    rtg, probe = returns_to_go(dataset), None
    gaps, first = {}, {}
    for alpha in (0.0, 0.3):
        learner = CRDTLearner("llm_crdt", cfg.replace(critic_cql=alpha), dataset.obs_dim, dataset.act_dim, 40,
                              1.0, seed=0)
        rng = np.random.default_rng(0)
        b = learner.batch(sample_segments(dataset, rtg, 16, 4, np.random.default_rng(5)))
        first[alpha] = learner.critic_update(b, *learner.td_targets(b))
        for _ in range(60):
            b = learner.batch(sample_segments(dataset, rtg, 16, 4, rng))
            learner.critic_update(b, *learner.td_targets(b))
        probe = probe or learner.batch(sample_segments(dataset, rtg, 64, 4, np.random.default_rng(9)))
        s, a = probe["states"], probe["actions"]
        far = torch.rand(a.shape, generator=torch.Generator().manual_seed(1)) * 2 - 1
        with torch.no_grad():
            gaps[alpha] = (learner.critics(s, a) - learner.critics(s, far)).mean().item()
    assert gaps[0.3] > gaps[0.0] + 0.01, gaps
    assert first[0.3] == pytest.approx(first[0.0], rel=1e-6)   # the log's critic loss is eq. (24)'s, penalty or not
    with pytest.raises(ValueError, match="critic_cql"):
        DTConfig(critic_cql=-1.0)


def test_a_critic_variant_is_probed_alone_with_eq_23_bootstrapping_from_the_behaviour_policy(dataset, tiny_gpt2):
    """Issue 33's critic-only probe (uavdc_core.pipeline.critic_trust): the stand-in for the target DT
    gives eq. (23) the policy's own action at the window's last state, so critics trained on the same
    data and seed differ only where the two policies do; the variant's fields reach the critics; the
    summary pairs each spread with its base by seed and calls a spread trusted only if its interval
    lies above zero."""
    from uavdc_core.pipeline import critic_trust as ct

    class Constant:  # a policy with SB3's predict
        def __init__(self, value):
            self.value, self.calls = value, 0

        def predict(self, obs, deterministic=True):
            self.calls += 1
            return np.full((len(obs), 3), self.value, np.float32), None

    states = torch.rand(5, 4, dataset.obs_dim)
    a = ct.BehaviourBootstrap(Constant(0.5), torch.device("cpu")).last_action(None, states, None, None, None)
    assert a.shape == (5, 3) and torch.all(a == 0.5)
    prof = load_profile("smoke")
    fields = {"backbone": tiny_gpt2, "n_layers": 2, "context_len": 4, "batch_size": 8, "steps": 30, "critic_warmup": 10,
              "device": "cpu", "precision": "fp32"}
    hover, up = Constant(-1.0), Constant(1.0)
    first, losses = ct.train_critics(prof, 0, fields, hover, dataset)
    assert len(losses) == 30 and np.all(np.isfinite(losses)) and hover.calls == 30
    assert first.cfg.compile is False and len(first.critics.critics) == 2
    again, _ = ct.train_critics(prof, 0, fields, Constant(-1.0), dataset)
    other, _ = ct.train_critics(prof, 0, fields, up, dataset)
    s, act = torch.as_tensor(dataset.observations[:50]), torch.as_tensor(dataset.actions[:50])
    with torch.no_grad():
        assert torch.equal(first.q1(s, act), again.q1(s, act))  # same data, seed and policy: the same critics
        assert not torch.allclose(first.q1(s, act), other.q1(s, act))  # the bootstrap reads the policy
    ten, _ = ct.train_critics(prof, 0, {**fields, "n_critics": 10, "steps": 2}, hover, dataset)
    assert len(ten.critics.critics) == 10
    # SARSA: eq. (23) bootstraps from the data's own action at the window's last step, and reads no policy
    acts = torch.rand(5, 4, 3)
    assert torch.equal(ct.DataBootstrap().last_action(None, states, acts, None, None), acts[:, -1])
    sarsa_policy = Constant(-1.0)
    sarsa, _ = ct.train_critics(prof, 0, {**fields, ct.BOOTSTRAP: ct.DATA}, sarsa_policy, dataset)
    with torch.no_grad():
        assert sarsa_policy.calls == 0 and not torch.allclose(sarsa.q1(s, act), first.q1(s, act))
    # IQL: one-step targets on an expectile value, and no policy read either
    iql_policy = Constant(-1.0)
    iql, iql_losses = ct.train_critics(prof, 0, {**fields, ct.BOOTSTRAP: ct.EXPECTILE, ct.EXPECTILE: 0.9},
                                       iql_policy, dataset)
    with torch.no_grad():
        assert iql_policy.calls == 0 and np.all(np.isfinite(iql_losses))
        assert not torch.allclose(iql.q1(s, act), sarsa.q1(s, act))
    with pytest.raises(ValueError, match="expectile must lie in"):
        ct.train_critics(prof, 0, {**fields, ct.BOOTSTRAP: ct.EXPECTILE, ct.EXPECTILE: 1.0}, iql_policy, dataset)
    with pytest.raises(ValueError, match="n_critic"):
        ct.variant_config(prof, 0, {"n_critic": 3})

    def record(variant, seed, base, far):
        return {"variant": variant, "seed": seed, "overrides": {}, "commit": "abc", "cpu_family": "F",
                "probe": {"returns": {"0.0": base, "0.3": far}, "q_over_return": 1.0}}
    summary = ct.trust_summary([record("a", 1, 1.0, 1.25), record("a", 0, 1.0, 1.2), record("a", 2, 1.5, 1.8),
                                record("b", 0, 1.0, 0.5), record("b", 1, 1.0, 1.3)])
    assert list(summary) == ["a", "b"] and summary["a"]["seeds"] == [0, 1, 2]
    assert summary["a"]["minus_base"]["0.3"]["mean"] == pytest.approx(0.25)
    assert ct.trusted_spreads(summary, "a") == ["0.3"] and ct.trusted_spreads(summary, "b") == []


@pytest.mark.parametrize("tau", [0.5, 0.9])
def test_the_expectile_value_is_the_expectile_of_q_over_the_datas_actions_and_its_targets_one_step(tau):
    """IQL's V (critic_trust.ExpectileValue): where Q of the data's actions at one state is 0 or 1 with
    equal weight, the tau-expectile solves tau (1 - e) = (1 - tau) e, so V -> tau; the targets are
    r_i + gamma V(s_{i+1}) in the critics' units, with nothing bootstrapped past a terminal."""
    from types import SimpleNamespace

    from uavdc_core.pipeline import critic_trust as ct

    class QIsTheAction:  # min over two target critics of Q(s, a) = a_0
        def __call__(self, states, actions):
            return torch.stack([actions[..., 0], actions[..., 0] + 1.0])

    cfg = SimpleNamespace(critic_hidden=8, critic_layers=1, critic_lr=1e-2, grad_clip=100.0, gamma=0.5)
    learner = SimpleNamespace(cfg=cfg, device=torch.device("cpu"), target_critics=QIsTheAction(), act_dim=1,
                              scaled=lambda r: 10.0 * r)
    value = ct.ExpectileValue(learner, 2, tau, seed=0)
    states = torch.zeros(64, 2)
    actions = torch.cat([torch.zeros(32, 1), torch.ones(32, 1)])
    for _ in range(800):
        value.fit(states, actions, torch.ones(64, dtype=torch.bool))
    with torch.no_grad():
        assert value.value(states[:1]).item() == pytest.approx(tau, abs=0.02)
        b = {"states": torch.zeros(1, 3, 2), "rewards": torch.tensor([[1.0, 2.0, 3.0]]),
             "terminals": torch.tensor([[False, True, False]]), "mask": torch.tensor([[False, True, True]])}
        td, where = value.targets(b)
        v = value.value(torch.zeros(1, 2)).item()
    assert td[0].tolist() == pytest.approx([10.0 + 0.5 * v, 20.0]) and where[0].tolist() == [False, True]


def test_the_datas_spread_is_measured_around_the_agent_that_collected_it(dataset, monkeypatch):
    """critic_trust.data_spread: a - mu(s) over the dataset's states, mu the agent's deterministic action."""
    from uavdc_core.pipeline import critic_trust as ct

    class Half:
        def predict(self, obs, deterministic=True):
            assert deterministic
            return np.full((len(obs), 3), 0.5, np.float32), None

    monkeypatch.setattr(ct, "_agent_and_data", lambda profile, seed: (None, Half(), dataset))
    out = ct.data_spread(None, [4])[4]
    gap = dataset.actions - 0.5
    np.testing.assert_allclose(out["std"], gap.std(axis=0), rtol=1e-5)
    assert out["median_norm"] == pytest.approx(float(np.median(np.linalg.norm(gap, axis=1))), rel=1e-5)
