"""Today's CriticEnsemble (N separate ``Critic`` MLPs, a Python loop and ``torch.stack``) against a
stacked ensemble (each layer's N weights one ``(N, out, in)`` parameter, one ``torch.baddbmm`` a
layer), at the ``cpu`` profile's shapes, fp32, one thread: are their results bit-identical, and how
much faster is the stacked one?

Three settings, each read from the profile (``--profile``, default ``cpu``):

* ``llm_crdt``: the twin critics of LLM-CRDT (``dt`` section: ``n_critics``, ``critic_hidden``,
  ``critic_layers``, Mish), as :class:`~uavdc_core.learn.crdt.learner.CRDTLearner` calls them: the
  update on B x (K-1) rows (``states[:, :-1]``), eq. (25)'s Q term on critic 1 alone on B x K rows
  with the gradient to the actions only, the target critics on B rows, fused AdamW (weight decay 0),
  ``clip_grad_norm_(grad_clip)``, ``soft_update(rho)``; compiled per critic with the project's
  :func:`~uavdc_core.learn.torch_support.compiled` where ``dt.compile``;
* ``td3_bc`` and ``sac_n``: the baselines' critics (``baselines`` section; 2 and ``n_critics``),
  foreach Adam, no clipping; the actor term on critic 1 (TD3+BC) or the minimum over all (SAC-N).
  The project runs them eager; their compiled rows are what compiling would give.

The observation has ``2 + 2 n_devices`` entries (the simulator's observation space), the action 3.

Implementations compared against today's (``current``), initialised from its weights:

* ``stacked``: baddbmm on the inputs broadcast to (N, rows, in) for the hidden layers; the 1-unit
  output layer critic by critic through ``F.linear`` on the slices (nn.Linear's own addmm: a
  baddbmm of (rows, h) @ (h, 1) rounds differently here); eq. (25)'s Q1 through ``F.linear`` on
  the slices ``W[0]``; the gradient norm of the clip taken over the per-critic slices in today's
  parameter order;
* ``stacked_plain`` (identity only): every layer, the output one too, as baddbmm;
* ``stacked_rows`` (identity only): the output layer as ``W (N, 1, h) @ h^T`` (its forward matches
  addmm, its backward hands the layer below a transposed gradient);
* ``stacked_naiveclip`` (identity only, where a setting clips): ``clip_grad_norm_`` on the stacked
  parameters themselves;
* ``vmap``: ``torch.func.stack_module_state`` + ``functional_call`` + ``torch.vmap``.

Identity: ``--steps`` training steps (update, Q term, target forward, soft update, in the learner's
order) on the same random batches; each check is ``torch.equal`` per critic, every step: the
outputs, the gradients before and after the clip, the parameters after the optimiser step, the Q
term's Q and its gradient to the actions, the target critics' outputs and parameters. Under
compile, ``stacked`` compiled is compared with ``current`` compiled (and ``current`` compiled with
``current`` eager, for scale).

Timing: the median over ``--rounds`` (implementations alternating) of the mean of ``--repeats``
calls, per phase: ``target`` (the target critics' forward, no grad), ``update`` (forward, loss,
backward, clip, optimiser step), ``actor`` (the Q term's forward and backward to the actions),
``soft`` (the lerp of the soft update); ``step`` is the median of the rounds' sums of the four.
The ratios are paired within each round: current / alternative, median [min, max] over the rounds.
``llm_crdt_clip`` repeats ``llm_crdt`` with ``grad_clip`` 1e-4, a clip that acts every step (at 0.25
the random batches' gradient norms stay below it and the clip is a no-op).

    TORCHINDUCTOR_CACHE_DIR=/tmp/inductor nice -n 10 .venv/bin/python benchmarks/bench_critic_ensemble.py
    .venv/bin/python benchmarks/bench_critic_ensemble.py --settings llm_crdt --no-compile --json out.json
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import json
import logging
import statistics
import time
from dataclasses import dataclass, field
from typing import Callable

import torch
import torch.nn.functional as F
from torch import nn

from uavdc_core import load_profile, provenance
from uavdc_core.learn.baseline_algos import ACTIVATIONS
from uavdc_core.learn.baselines import BaselineConfig
from uavdc_core.learn.crdt import DTConfig
from uavdc_core.learn.crdt.build import CRITIC_SEED_OFFSET
from uavdc_core.learn.crdt.segments import masked_mean
from uavdc_core.learn.networks import CriticEnsemble, soft_update
from uavdc_core.learn.torch_support import compiled, compiled_function, frozen

PHASES = ("target", "update", "actor", "soft")


# ---------------------------------------------------------------------------------------------
# The alternative ensembles
# ---------------------------------------------------------------------------------------------
class StackedCriticEnsemble(nn.Module):
    """Today's ensemble with each layer's N weights held as one (N, out, in) parameter (and its
    biases as one (N, out)), evaluated with one baddbmm a hidden layer. A 1-unit output layer:
    ``last="loop"`` critic by critic with F.linear (bit-identical to today's), ``"rows"`` as
    W (N, 1, h) @ h^T, ``"plain"`` as baddbmm like the others."""

    def __init__(self, source: CriticEnsemble, last: str = "loop"):
        super().__init__()
        linears = [[m for m in c.net if isinstance(m, nn.Linear)] for c in source.critics]
        self.n, self.depth, self.last = len(linears), len(linears[0]), last
        self.activation = next(type(m) for m in source.critics[0].net if not isinstance(m, nn.Linear))()
        for layer in range(self.depth):  # registered weight, bias, weight, ...: a critic's own order
            self.register_parameter(f"w{layer}", nn.Parameter(
                torch.stack([lin[layer].weight.detach() for lin in linears]).clone()))
            self.register_parameter(f"b{layer}", nn.Parameter(
                torch.stack([lin[layer].bias.detach() for lin in linears]).clone()))

    def layers(self) -> list[tuple[torch.Tensor, torch.Tensor]]:
        return [(getattr(self, f"w{i}"), getattr(self, f"b{i}")) for i in range(self.depth)]

    def layer_params(self) -> list[torch.Tensor]:
        """The stacked tensors in one critic's parameter order (weight, bias, weight, ...)."""
        return [t for wb in self.layers() for t in wb]

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        x = torch.cat([obs, act], dim=-1)
        lead = x.shape[:-1]
        h = x.reshape(-1, x.shape[-1]).expand(self.n, -1, -1)                # (N, rows, in)
        for i, (w, b) in enumerate(self.layers()):
            if w.shape[1] == 1 and self.last == "loop":  # nn.Linear's own addmm, critic by critic
                h = torch.stack([F.linear(h_i, w_i, b_i) for h_i, w_i, b_i in zip(h.unbind(0), w, b)])
            elif w.shape[1] == 1 and self.last == "rows":
                h = torch.baddbmm(b[:, :, None], w, h.transpose(1, 2)).transpose(1, 2)  # (N, rows, 1)
            else:
                h = torch.baddbmm(b[:, None, :], h, w.transpose(1, 2))      # (N, rows, out)
            if i < self.depth - 1:
                h = self.activation(h)
        return h.squeeze(-1).reshape(self.n, *lead)                         # (N, ...)

    def member(self, index: int, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        """Critic ``index`` alone (eq. (25)'s Q1), through F.linear on the slices: nn.Linear's ops."""
        h = torch.cat([obs, act], dim=-1)
        for i, (w, b) in enumerate(self.layers()):
            h = F.linear(h, w[index], b[index])
            if i < self.depth - 1:
                h = self.activation(h)
        return h.squeeze(-1)


class VmapCriticEnsemble(nn.Module):
    """torch.func.stack_module_state + functional_call + vmap over one meta-device critic."""

    def __init__(self, source: CriticEnsemble):
        super().__init__()
        params, _ = torch.func.stack_module_state(list(source.critics))
        self.names = list(params)
        self.n = len(source.critics)
        self.stacked = nn.ParameterList(nn.Parameter(params[k].detach().clone()) for k in self.names)
        object.__setattr__(self, "base", copy.deepcopy(source.critics[0]).to("meta"))  # not a submodule

    def layer_params(self) -> list[torch.Tensor]:
        return list(self.stacked)

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        def one(p, o, a):
            return torch.func.functional_call(self.base, dict(zip(self.names, p)), (o, a))
        return torch.vmap(one, in_dims=(0, None, None))(tuple(self.stacked), obs, act)

    def member(self, index: int, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        return torch.func.functional_call(self.base, {k: p[index] for k, p in zip(self.names, self.stacked)},
                                          (obs, act))


def per_critic(module: nn.Module, grad: bool = False) -> list[torch.Tensor]:
    """The ensemble's tensors (or their gradients) as today's ``parameters()`` lists them: critic 1's
    weight, bias, ..., then critic 2's; slices of the stacked parameters for the alternatives."""
    if isinstance(module, CriticEnsemble):
        return [p.grad if grad else p for p in module.parameters()]
    stacked = [p.grad if grad else p for p in module.layer_params()]
    return [t[i] for i in range(module.n) for t in stacked]


# ---------------------------------------------------------------------------------------------
# Settings: the learners' calls at a profile's shapes
# ---------------------------------------------------------------------------------------------
@dataclass
class Setting:
    name: str
    n: int
    hidden: int
    layers: int
    activation: type[nn.Module]
    obs_dim: int
    act_dim: int
    update_lead: tuple[int, ...]          # leading shape of the critic update's rows
    actor_lead: tuple[int, ...]           # of eq. (25)'s / the actor's Q term
    target_lead: tuple[int, ...]          # of the target critics' bootstrap
    make_optim: Callable[[list[nn.Parameter]], torch.optim.Optimizer]
    clip: float | None
    rho: float
    actor_mode: str                       # "q1" (critic 1 alone) or "min" (minimum over all)
    actor_loss: str                       # "normalised" (LLM-CRDT), "td3" or "mean"
    update_loss: str                      # "masked" (eq. 24, summed over critics) or "mean"
    seed: int = 0
    compiled_in_project: bool = False
    notes: str = ""

    def rows(self) -> dict[str, int]:
        prod = lambda t: int(torch.tensor(t).prod())  # noqa: E731
        return {"update": prod(self.update_lead), "actor": prod(self.actor_lead), "target": prod(self.target_lead)}


def settings(profile: str) -> dict[str, Setting]:
    prof = load_profile(profile)
    obs_dim, act_dim = 2 + 2 * prof.system.n_devices, 3
    dt = prof.section("dt", DTConfig, "llm_crdt")
    B, K = dt.batch_size, dt.context_len
    out = {"llm_crdt": Setting(
        "llm_crdt", dt.n_critics, dt.critic_hidden, dt.critic_layers, nn.Mish, obs_dim, act_dim,
        (B, K - 1), (B, K), (B,),
        lambda ps, lr=dt.critic_lr: torch.optim.AdamW(ps, lr=lr, weight_decay=0.0, fused=True),
        dt.grad_clip, dt.rho, "q1", "normalised", "masked", compiled_in_project=dt.compile,
        notes=f"critic_precision={dt.critic_precision}, dt.compile={dt.compile}")}
    for method in ("td3_bc", "sac_n"):
        bc = prof.section("baselines", BaselineConfig, method)
        n = 2 if method == "td3_bc" else bc.n_critics
        out[method] = Setting(
            method, n, bc.critic_hidden, bc.critic_layers, ACTIVATIONS[bc.critic_activation], obs_dim, act_dim,
            (bc.batch_size,), (bc.batch_size,), (bc.batch_size,),
            lambda ps, lr=bc.critic_lr: torch.optim.Adam(ps, lr=lr, foreach=True),
            None, bc.tau, "q1" if method == "td3_bc" else "min", "td3" if method == "td3_bc" else "mean", "mean")
    # the same with a clip that always acts: the clip's total norm decides the last bits of every
    # gradient (at grad_clip 0.25 the random batches' norms may stay below it, the clip a no-op)
    out["llm_crdt_clip"] = dataclasses.replace(out["llm_crdt"], name="llm_crdt_clip", clip=1e-4,
                                               notes="llm_crdt with grad_clip 1e-4: the clip acts every step")
    return out


def make_batch(s: Setting, g: torch.Generator) -> dict[str, torch.Tensor]:
    r = lambda *shape: torch.rand(shape, generator=g)  # noqa: E731
    return {"obs_u": r(*s.update_lead, s.obs_dim), "act_u": r(*s.update_lead, s.act_dim) * 2 - 1,
            "y": r(*s.update_lead) * 0.05, "mask_u": r(*s.update_lead) < 0.9,
            "obs_a": r(*s.actor_lead, s.obs_dim), "act_a": r(*s.actor_lead, s.act_dim) * 2 - 1,
            "mask_a": r(*s.actor_lead) < 0.9,
            "obs_t": r(*s.target_lead, s.obs_dim), "act_t": r(*s.target_lead, s.act_dim) * 2 - 1}


def current_ensemble(s: Setting) -> CriticEnsemble:
    with torch.random.fork_rng(devices=[]):  # as build_critics seeds them
        torch.manual_seed(s.seed + CRITIC_SEED_OFFSET)
        return CriticEnsemble(s.obs_dim, s.act_dim, s.n, s.hidden, s.layers, s.activation)


class Rig:
    """One implementation's online critics, target critics and optimiser, and the learner's calls."""

    def __init__(self, s: Setting, kind: str, source: CriticEnsemble, compile_: bool, clip: str = "exact"):
        self.s, self.kind, self.clip_mode, self.compile = s, kind, clip, compile_
        self.clip_active = 0  # identity steps whose gradient norm exceeded the clip
        if kind == "current":
            self.critics = copy.deepcopy(source)
        elif kind == "stacked":
            self.critics = StackedCriticEnsemble(source, "loop")
        elif kind == "stacked_rows":
            self.critics = StackedCriticEnsemble(source, "rows")
        elif kind == "stacked_plain":
            self.critics = StackedCriticEnsemble(source, "plain")
        elif kind == "vmap":
            self.critics = VmapCriticEnsemble(source)
        else:
            raise ValueError(kind)
        self.target = copy.deepcopy(self.critics).requires_grad_(False)
        if kind == "vmap":
            object.__setattr__(self.target, "base", self.critics.base)
        self.optim = s.make_optim(list(self.critics.parameters()))
        if kind == "current":
            self.q1 = self.critics.critics[0]
            for critic in (*self.critics.critics, *self.target.critics):  # as CRDTLearner does
                compiled(critic, compile_)
        else:
            compiled(self.critics, compile_)
            compiled(self.target, compile_)
            member = compiled_function(self.critics.member, compile_)
            self.q1 = lambda o, a: member(0, o, a)

    # -- the phases ----------------------------------------------------------------------------
    def target_forward(self, b) -> torch.Tensor:
        with torch.no_grad():
            q = self.target(b["obs_t"], b["act_t"])
        q.min(dim=0)  # the bootstrap's minimum, as the learners take it
        return q

    def update(self, b, record: bool = False) -> dict[str, object]:
        s = self.s
        q = self.critics(b["obs_u"], b["act_u"])
        if s.update_loss == "masked":
            loss = sum(masked_mean((q_h - b["y"]) ** 2, b["mask_u"]) for q_h in q)
        else:
            loss = (q - b["y"]).pow(2).mean(dim=1).sum()
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        out = {}
        if record:
            out["update/q"] = list(q.detach())
            out["update/grads"] = [g.clone() for g in per_critic(self.critics, grad=True)]
        if s.clip is not None:
            params = list(self.critics.parameters())
            if self.kind == "current" or self.clip_mode == "naive":
                total = nn.utils.clip_grad_norm_(params, s.clip)
            else:  # today's total norm: the per-critic slices' norms, in today's order
                total = nn.utils.get_total_norm(per_critic(self.critics, grad=True))
                nn.utils.clip_grads_with_norm_(params, s.clip, total)
            if record:
                self.clip_active += int(total > s.clip)  # clipping scaled the gradients
            if record:
                out["update/grads_clipped"] = [g.clone() for g in per_critic(self.critics, grad=True)]
        self.optim.step()
        if record:
            out["update/params"] = [p.detach().clone() for p in per_critic(self.critics)]
        return out

    def actor(self, b) -> tuple[torch.Tensor, torch.Tensor]:
        s = self.s
        a = b["act_a"].clone().requires_grad_(True)
        with frozen(self.critics):
            if s.actor_mode == "q1":
                q = self.q1(b["obs_a"], a)
            else:
                q = self.critics(b["obs_a"], a).min(dim=0).values
        if s.actor_loss == "normalised":
            loss = -masked_mean(q, b["mask_a"]) / masked_mean(q.abs(), b["mask_a"]).detach().clamp(min=1e-6)
        elif s.actor_loss == "td3":
            loss = -(2.5 / q.abs().mean().detach()) * q.mean()
        else:
            loss = -q.mean()
        loss.backward()
        return q.detach(), a.grad

    def soft(self) -> None:
        soft_update(self.target, self.critics, self.s.rho)

    def step(self, b, record: bool = True) -> dict[str, object]:
        """One step in the learner's order; what each phase produced, per critic."""
        out = {"target/q": list(self.target_forward(b))}
        out |= self.update(b, record)
        q, g = self.actor(b)
        out["actor/q"], out["actor/grad_actions"] = [q], [g]
        self.soft()
        out["target/params"] = [p.detach().clone() for p in per_critic(self.target)]
        return out


# ---------------------------------------------------------------------------------------------
# Identity and timing
# ---------------------------------------------------------------------------------------------
@dataclass
class Check:
    equal_steps: int = 0
    steps: int = 0
    first_mismatch: int | None = None
    max_abs: float = 0.0

    def add(self, step: int, ref: list[torch.Tensor], got: list[torch.Tensor]) -> None:
        self.steps += 1
        same = len(ref) == len(got) and all(torch.equal(r, x) for r, x in zip(ref, got))
        if same:
            self.equal_steps += 1
        elif self.first_mismatch is None:
            self.first_mismatch = step
        if len(ref) == len(got):
            self.max_abs = max(self.max_abs, max(float((r.double() - x.double()).abs().max()) for r, x in zip(ref, got)))

    def text(self) -> str:
        if self.first_mismatch is None:
            return f"identical {self.equal_steps}/{self.steps}"
        return f"DIFF from step {self.first_mismatch} ({self.equal_steps}/{self.steps} equal, max |d| {self.max_abs:.2e})"


def identity(ref: Rig, others: dict[str, Rig], s: Setting, steps: int, seed: int,
             errors: dict[str, str]) -> dict[str, dict[str, Check]]:
    """``steps`` lockstep steps on the same batches; per implementation, per check. An
    implementation that raises is dropped from ``others`` and its error kept in ``errors``."""
    g = torch.Generator().manual_seed(seed)
    checks: dict[str, dict[str, Check]] = {k: {} for k in others}
    for step in range(1, steps + 1):
        b = make_batch(s, g)
        want = ref.step(b)
        for name, rig in list(others.items()):
            try:
                got = rig.step(b)
            except Exception as e:  # noqa: BLE001  (vmap under compile, say)
                errors[name] = f"step {step}: {type(e).__name__}: {str(e).splitlines()[0][:300]}"
                others.pop(name)
                continue
            for key, value in want.items():
                checks[name].setdefault(key, Check()).add(step, value, got[key])
    return checks


def timed(fn: Callable[[], object], repeats: int) -> float:
    t = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - t) / repeats


def timings(rigs: dict[str, Rig], s: Setting, rounds: int, repeats: int) -> dict[str, dict[str, float]]:
    """Median ms per phase and implementation; implementations alternate within each round."""
    b = make_batch(s, torch.Generator().manual_seed(123))
    phases = {"target": lambda r: r.target_forward(b), "update": lambda r: r.update(b),
              "actor": lambda r: r.actor(b), "soft": lambda r: r.soft()}
    samples = {k: {p: [] for p in PHASES} for k in rigs}
    for rig in rigs.values():  # warm-up (and any last recompile)
        for p in PHASES:
            for _ in range(3):
                phases[p](rig)
    for _ in range(rounds):
        for name, rig in rigs.items():
            for p in PHASES:
                samples[name][p].append(timed(lambda: phases[p](rig), repeats) * 1e3)
    for d in samples.values():
        d["step"] = [sum(d[p][i] for p in PHASES) for i in range(rounds)]
    out = {k: {p: statistics.median(v) for p, v in d.items()} for k, d in samples.items()}
    for k in rigs:  # paired: current / k within each round, then the median and range over rounds
        if k != "current":
            ratios = {p: sorted(a / b for a, b in zip(samples["current"][p], samples[k][p])) for p in samples[k]}
            out[f"current/{k}"] = {p: (statistics.median(r), r[0], r[-1]) for p, r in ratios.items()}
    return out


class _Recorder(logging.Handler):
    """Dynamo's warnings (a recompile limit reached falls back to eager)."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record):
        self.messages.append(record.getMessage().splitlines()[0][:200])


def run_setting(s: Setting, compile_: bool, steps: int, rounds: int, repeats: int, with_vmap: bool) -> dict:
    torch._dynamo.reset()
    graphs_before = int(torch._dynamo.utils.counters["stats"].get("unique_graphs", 0))
    rec = _Recorder()
    logging.getLogger("torch._dynamo").addHandler(rec)
    source = current_ensemble(s)
    result: dict = {"setting": s.name, "compile": compile_, "rows": s.rows(), "n": s.n, "hidden": s.hidden,
                    "layers": s.layers, "obs_dim": s.obs_dim, "act_dim": s.act_dim, "errors": {}}
    t0 = time.perf_counter()
    ref = Rig(s, "current", source, compile_)
    others = {"stacked": Rig(s, "stacked", source, compile_)}
    if not compile_:
        others["stacked_plain"] = Rig(s, "stacked_plain", source, False)
        others["stacked_rows"] = Rig(s, "stacked_rows", source, False)
        if s.clip is not None:
            others["stacked_naiveclip"] = Rig(s, "stacked", source, False, clip="naive")
    else:
        others["current_eager"] = Rig(s, "current", source, False)  # compiled current vs eager current
    if with_vmap:
        others["vmap"] = Rig(s, "vmap", source, compile_)
    checks = identity(ref, others, s, steps, s.seed + 1, result["errors"])
    result["identity"] = {k: {c: vars(v) | {"text": v.text()} for c, v in d.items()} for k, d in checks.items()}
    result["identity_s"] = time.perf_counter() - t0
    result["clip_active"] = {k: f"{r.clip_active}/{steps}" for k, r in {"current": ref, **others}.items()
                             if s.clip is not None}
    timed_rigs = {"current": ref} | {k: v for k, v in others.items() if k in ("stacked", "vmap")}
    result["ms"] = timings(timed_rigs, s, rounds, repeats)
    result["unique_graphs"] = int(torch._dynamo.utils.counters["stats"].get("unique_graphs", 0)) - graphs_before
    result["dynamo_warnings"] = sorted(set(rec.messages))
    logging.getLogger("torch._dynamo").removeHandler(rec)
    return result


def print_result(r: dict) -> None:
    mode = "compiled" if r["compile"] else "eager"
    print(f"\n== {r['setting']} ({mode}): N={r['n']}, {r['layers']} x {r['hidden']}, in {r['obs_dim']}+{r['act_dim']}, "
          f"rows {r['rows']}")
    for name, d in r["identity"].items():
        versus = "current eager" if name == "current_eager" else "current"
        print(f"  identity {name} vs {versus if name != 'current_eager' else 'current compiled'}:")
        for c, v in d.items():
            print(f"    {c:24s} {v['text']}")
    for name, e in r["errors"].items():
        print(f"  {name}: failed: {e}")
    if r.get("clip_active"):
        print("  clip acted on steps:", ", ".join(f"{k} {v}" for k, v in r["clip_active"].items()))
    ms = r["ms"]
    cols = (*PHASES, "step")
    print(f"  {'ms (median)':16s}" + "".join(f"{p:>18s}" for p in cols))
    for name, d in ms.items():
        if "/" not in name:
            print(f"  {name:16s}" + "".join(f"{d[p]:18.3f}" for p in cols))
    for name, d in ms.items():
        if "/" in name:  # median [min, max] of the per-round ratios
            print(f"  {name:16s}" + "".join(f"{d[p][0]:7.2f}x [{d[p][1]:.2f},{d[p][2]:.2f}]" for p in cols))
    if r["dynamo_warnings"]:
        print("  dynamo warnings:", *r["dynamo_warnings"], sep="\n    ")
    print(f"  unique graphs compiled: {r['unique_graphs']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--settings", nargs="+", default=["llm_crdt", "llm_crdt_clip", "td3_bc", "sac_n"])
    ap.add_argument("--steps", type=int, default=20, help="training steps of the identity check")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--no-compile", action="store_true", help="eager only")
    ap.add_argument("--compile-only", action="store_true")
    ap.add_argument("--no-vmap", action="store_true")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch._inductor.config.compile_threads = 1
    print(f"CPU family: {provenance.cpu_family()}, torch {torch.__version__}, threads {torch.get_num_threads()}, fp32")
    all_settings = settings(args.profile)
    modes = [False, True]
    if args.no_compile:
        modes = [False]
    if args.compile_only:
        modes = [True]
    results = []
    for name in args.settings:
        s = all_settings[name]
        print(f"\n{name}: {s.notes}" if s.notes else f"\n{name}: project runs it eager")
        for mode in modes:
            t = time.perf_counter()
            r = run_setting(s, mode, args.steps, args.rounds, args.repeats, not args.no_vmap)
            r["wall_s"] = time.perf_counter() - t
            print_result(r)
            print(f"  ({r['wall_s']:.0f} s)")
            results.append(r)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"cpu_family": provenance.cpu_family(), "torch": torch.__version__,
                       "threads": torch.get_num_threads(), "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
