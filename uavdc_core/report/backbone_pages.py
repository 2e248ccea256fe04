"""Pages 07 (LoRA rank) and 08 (context length and backbone): each page's figures, tables and
sentences from its one measurement (:func:`lora_study`, :func:`context_study`), and the results
it writes. What a measurement trains is trained on first use, in the order the page shows it."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from functools import cache, cached_property
from typing import Any

import numpy as np

from . import pages, paper
from .results import ContextBackboneResults, LoraRankResults
from .views import Figure, Shown, Table, Text
from ..pipeline import experiments as ex
from ..pipeline import studies

__all__ = ["context_found", "rank_words", "LoraStudy", "lora_study", "gpt2_counts", "gpt2_totals_table", "gpt2_lora_table",
           "increments_match", "gpt2_text", "full_rank_words", "ranks_table", "main_point", "main_rank_words", "ranks_figure", "lora_budget_table", "lora_results", "PAPER_TABLE_III",
           "GPT2_SHOWN", "describe", "ContextStudy", "context_study", "backbone_words", "backbones_table", "depth_text",
           "context_figure", "context_table", "main_context_words", "used_text", "context_budget_table", "context_results", "layer_words"]


def rank_words(r) -> str:
    return "full fine-tuning" if r == "full" else f"r = {r}"


# -- page 07 ----------------------------------------------------------------------------------------
@dataclass
class LoraStudy:
    """Page 07: LLM-CRDT at each LoRA rank, and the parameter counts of the paper's Table II."""
    profile: Any
    ranks: list
    dtcfg: Any
    trained_cfg: Any

    @cached_property
    def results(self) -> dict[Any, list[dict]]:
        return studies.lora_ranks(self.profile, self.ranks)

    @cached_property
    def summary(self) -> dict[Any, dict]:
        return {r: ex.summarise({"llm_crdt": self.results[r]})["llm_crdt"] for r in self.ranks}

    @cached_property
    def counts(self) -> dict[Any, dict]:
        from ..learn.crdt import count_parameters
        prof, dtcfg = self.profile, self.dtcfg
        return {r: count_parameters(self.trained_cfg, prof.system.n_devices, r, dtcfg.lora_alpha,
                                    horizon=prof.system.horizon, critic_hidden=dtcfg.critic_hidden,
                                    critic_layers=dtcfg.critic_layers) for r in self.ranks}

    @cached_property
    def check(self) -> dict | None:
        prof = self.profile
        return (studies.budget_checks(studies.lora_points(prof, self.ranks),
                                      {r: {"llm_crdt": self.results[r]} for r in self.ranks}, rank_words)
                if studies.checked(prof, "lora") else None)


def lora_study(prof, ranks: list | None = None) -> LoraStudy:
    """Check page 07's parameters; the models are trained when the page first shows them."""
    from ..learn.backbones import backbone_config
    from ..learn.crdt import DTConfig
    dtcfg = studies.study_profile(prof, "lora").section("dt", DTConfig)
    trained_cfg = backbone_config(dtcfg.backbone)
    if dtcfg.n_layers:
        trained_cfg.num_hidden_layers = dtcfg.n_layers
    hidden = trained_cfg.hidden_size
    ranks = studies.lora_grid(prof) if ranks is None else ranks   # with the main comparison's rank
    if not isinstance(ranks, (list, tuple)) or not ranks:
        raise ValueError(f"parameter 'ranks' must be a non-empty list of ints in [0, {hidden}] or 'full', got {ranks!r}")
    for r in ranks:
        if r != "full" and (isinstance(r, bool) or not isinstance(r, int) or not 0 <= r <= hidden):
            raise ValueError(f"parameter 'ranks' must hold ints in [0, hidden size = {hidden}] or 'full', got {r!r}")
    return LoraStudy(prof, ranks, dtcfg, trained_cfg)


@cache
def gpt2_counts() -> dict[Any, dict]:
    """LLM-CRDT's parameters on the paper's GPT-2 (124M), N = 100, at each rank of its Table II
    (counted once a process: five tables and sentences of page 07 read them; none changes them)."""
    from transformers import GPT2Config

    from ..learn.crdt import count_parameters
    return {r: count_parameters(GPT2Config(), 100, r) for r in paper.TABLE_II}


def gpt2_totals_table() -> Table:
    gpt2, theirs = gpt2_counts(), paper.TABLE_II
    return Table({rank_words(r): {"ours: total": gpt2[r]["total"], "the paper: total": theirs[r][1],
                                  "ours − the paper": gpt2[r]["total"] - theirs[r][1]} for r in theirs}, index="rank",
                 fmt={"ours: total": "{:,}", "the paper: total": "{:,}", "ours − the paper": "{:+,}"},
                 caption="Total parameters of LLM-CRDT on the paper's GPT-2 (124M) configuration, $N$ = 100: ours beside "
                         "the paper's Table II.", name="p07-gpt2-totals")


def gpt2_lora_table() -> Table:
    gpt2, theirs = gpt2_counts(), paper.TABLE_II
    base = gpt2[0]["total"]
    return Table({rank_words(r): {"ours: LoRA increment": gpt2[r]["total"] - base,
                                  "the paper: increment": theirs[r][1] - theirs[0][1],
                                  "ours: trainable (%)": 100 * gpt2[r]["trainable_fraction"],
                                  "the paper: trainable (%)": theirs[r][2]} for r in theirs}, index="rank",
                 fmt={"ours: LoRA increment": "{:,}", "the paper: increment": "{:,}", "ours: trainable (%)": "{:.2f}",
                      "the paper: trainable (%)": "{:.2f}"},
                 caption="What each rank adds over r = 0, and the share of trainable parameters: ours beside the "
                         "paper's.", name="p07-gpt2-lora")


def increments_match() -> bool:
    """Whether our LoRA increments over r = 0 on GPT-2 equal the paper's Table II's."""
    gpt2, theirs = gpt2_counts(), paper.TABLE_II
    return all(gpt2[r]["total"] - gpt2[0]["total"] == theirs[r][1] - theirs[0][1] for r in (8, 16, 24, 32))


def gpt2_text() -> Text:
    import torch
    from transformers import GPT2Config, GPT2Model
    gpt2, theirs, match = gpt2_counts(), paper.TABLE_II, increments_match()
    offset = {r: gpt2[r]["total"] - theirs[r][1] for r in theirs}  # ours − the paper, as in the table
    constant = len({offset[r] for r in (0, 8, 16, 24, 32)}) == 1
    full_added = theirs["full"][1] - theirs[0][1]  # what the paper's full row adds over r = 0
    full_offset = offset["full"]
    with torch.device("meta"):  # GPT-2 itself, counted without weights
        n_gpt2 = sum(p.numel() for p in GPT2Model(GPT2Config()).parameters())
    return Text(
        f"The LoRA increments {'equal' if match else 'differ from'} the paper's exactly. From $r = 0$ to "
        f"$r = 32$ the totals differ by {'a constant' if constant else 'between'} "
        + pages.minus(f"{offset[0]:+,}" if constant else f"{min(offset.values()):+,} and {max(offset.values()):+,}")
        + " parameters (ours − the paper): the paper's encoder, decoder and critics are not described to the parameter, "
        "so ours (the architecture of Section III-B with 3×512 Mish critics) need not match, while the increments, which "
        "only depend on GPT-2 and the rank, do.\n\n"
        f"Full fine-tuning is the exception, and an anomaly of the paper: it adds no parameter, it only makes every "
        f"parameter trainable, so our total at full fine-tuning is our total at $r = 0$ ({gpt2['full']['total']:,}). The "
        f"paper's Table II gives {theirs['full'][1]:,} instead, {full_added:,} more than its own $r = 0$ row and "
        f"{theirs['full'][1] / n_gpt2:.1f} times the {n_gpt2:,} parameters of GPT-2 itself; hence our "
        f"{pages.minus(f'{full_offset:+,}')} in that row. {full_rank_words(gpt2, full_added)} Our trainable "
        f"share at full fine-tuning is {100 * gpt2['full']['trainable_fraction']:.1f} %, not 100 %: GPT-2's "
        f"token-embedding table ({gpt2['full']['token_embeddings']:,} parameters) is counted in the total, as the "
        "paper counts it, but never trains, because the DT feeds the backbone its own tokens (`inputs_embeds`).")


def full_rank_words(gpt2: dict, full_added: int) -> str:
    """The paper's own reading of its full-fine-tuning row, r = d_LLM (Section V-D), checked against the
    increment per rank that the LoRA rows share (``gpt2``: :func:`gpt2_counts`): LoRA at that rank would
    add that increment × d_LLM, not the row's ``full_added``, so neither reading explains it (review 7)."""
    from transformers import GPT2Config
    d_llm, ranks = GPT2Config().n_embd, [r for r in gpt2 if r != "full" and r > 0]
    per = {(gpt2[r]["total"] - gpt2[0]["total"]) / r for r in ranks}
    if len(per) != 1:
        return "The paper labels the row $r = d_{\\rm LLM}$, but our LoRA increments are not one count per rank."
    step = int(per.pop())
    return (f"The paper labels the row $r = d_{{\\rm LLM}}$ = {d_llm} (its Table II, and “$r=d_{{\\rm LLM}}$ represents "
            f"full-parameter fine-tuning”); LoRA at that rank would add {step:,} × {d_llm} = {step * d_llm:,} parameters "
            f"by the increment per rank of the rows above, not the row's {full_added:,}, so neither reading (full "
            "fine-tuning, which adds none, or LoRA at that rank) explains its count.")


def ranks_table(s: LoraStudy) -> Shown:
    """The backbone in words, then LLM-CRDT's efficiency at each rank beside the paper's."""
    theirs, summary, counts = paper.TABLE_II, s.summary, s.counts
    info = s.results[s.ranks[0]][0]["info"]["backbone"]
    table_i = pages.is_table_i(s.profile.system)  # only there are the paper's efficiencies comparable with ours
    # where ours come from, said once inside the policy's sentence (review 15, B15-14)
    text = Text(f"Backbone: {pages.describe_backbone(info)}."
                + ("" if table_i else
                   f" {pages.other_system_words('The paper’s efficiencies (GPT-2)', pages.system_words(s.profile.system))}."))

    def versus(r) -> dict[str, Any]:
        return ({"the paper (MB/J, GPT-2)": theirs[r][0] if r in theirs else None,
                 "ours − the paper": summary[r]["mean"] - theirs[r][0] if r in theirs else None} if table_i else {})
    table = Table({rank_words(r): {"ours (MB/J)": pages.fmt_ci(summary[r]), **versus(r),
                                   "params used": counts[r]["used"],
                                   "trainable (% of used)": 100 * counts[r]["trainable"] / counts[r]["used"]}
                   for r in s.ranks},
                  index="rank", fmt={"the paper (MB/J, GPT-2)": "{:.4f}", "ours − the paper": "{:+.3f}",
                                     "params used": "{:,}", "trainable (% of used)": "{:.2f}"},
                  caption="Effect of LoRA adapter rank (the paper's Table II): LLM-CRDT's energy efficiency at each rank "
                          "on this book's backbone, mean ± 95 % interval over training seeds; its parameters without the "
                          f"backbone's token-embedding table ({counts[s.ranks[0]]['token_embeddings']:,}), which the DT "
                          "never reads"
                          + (", beside the paper's (on GPT-2)." if table_i else ".") + main_rank_words(s), name="p07-ranks")
    return Shown((text, table))


def main_point(prof, points: studies.Points, study: str):
    """The point of ``study`` (``points``, :data:`~uavdc_core.pipeline.studies.Points`) whose LLM-CRDT models are the
    main comparison's: the same job keys, seed by seed, as page 05 finds its 100 % share's (review 14, B14-9); None
    where no point's are (another budget, other seeds or another setting). Pages 07 and 08 both read it (review 15,
    B15-11), so that neither says "the same models" by a rule of its own."""
    seeds = studies.study_seeds(prof, study)
    main = [ex.job_key(p, j) for p, j in ex.tasks(prof, ["llm_crdt"])]
    return next((k for k, (p, fields) in points.items()
                 if [ex.job_key(pp, j) for pp, j in ex.tasks(p, ["llm_crdt"], seeds, **fields)] == main), None)


def main_rank_words(s: LoraStudy) -> str:
    """Which row holds the main comparison's own models (:func:`main_point`): its rank (``dt.lora_rank``), which the
    study always trains (:func:`~uavdc_core.pipeline.studies.lora_grid`), where the study runs at the main
    comparison's budgets and seeds."""
    main = main_point(s.profile, studies.lora_points(s.profile, s.ranks), "lora")
    if main is None:
        return ""
    return (f" The {rank_words(main)} row is the main comparison's LLM-CRDT ({{numref}}`tbl-p03-methods`): the same "
            "models, this profile's own rank.")


def ranks_figure(s: LoraStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import EFFICIENCY, error_bars, legend_outside, style
    theirs, summary, ranks = paper.TABLE_II, s.summary, s.ranks
    table_i = pages.is_table_i(s.profile.system)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    means = [summary[r]["mean"] for r in ranks]
    ticks = [rank_words(r).removeprefix("r = ") for r in ranks]   # "0", "4", "full fine-tuning"
    ax.bar(ticks, means, yerr=error_bars(means, [summary[r]["ci95"] for r in ranks]), capsize=3,
           color=style("llm_crdt")["color"], alpha=0.6, label="LLM-CRDT (ours)")
    for i, r in enumerate(ranks):
        vals = summary[r].get("values") or []
        ax.plot(np.full(len(vals), i), vals, ".", color="k", ms=4, label="one training seed" if i == 0 else None)
    if table_i:  # the paper's markers only beside numbers of the same system
        ax.plot([t for t, r in zip(ticks, ranks) if r in theirs], [theirs[r][0] for r in ranks if r in theirs], "D", mfc="none",
                mec="k", ms=8, label="the paper (GPT-2)")
    ax.set_xlabel("LoRA rank $r$")
    ax.set_ylabel(EFFICIENCY)
    ax.grid(alpha=0.3, axis="y")
    legend_outside(ax)
    return Figure(fig, "p07-ranks",
                  "LLM-CRDT's energy efficiency at each LoRA rank $r$ and with full fine-tuning; dots are each "
                  "training seed's model" + (", hollow diamonds the paper's Table II" if table_i else "")
                  + f". {pages.intervals(s.profile, study='lora', what='error bars', mark='bar')}")


def lora_budget_table(s: LoraStudy):
    return pages.budget_view(s.check, studies.study_overrides(s.profile, "lora"), "p07-budgets", point="",
                             episodes=pages.check_episode_words(s.profile))


def lora_results(s: LoraStudy) -> LoraRankResults:
    """What page 07 writes for the claims page and the tests."""
    gpt2, check = gpt2_counts(), s.check
    return LoraRankResults(
        ranks=[str(r) for r in s.ranks], efficiency={str(r): s.summary[r] for r in s.ranks},
        gpt2_counts={str(r): gpt2[r] for r in paper.TABLE_II}, gpt2_increments_match_paper=increments_match(),
        trained_counts={str(r): s.counts[r] for r in s.ranks}, backbone=s.results[s.ranks[0]][0]["info"]["backbone"],
        paper={str(k): v for k, v in paper.TABLE_II.items()},
        budget_check=check and check["methods"], budget_check_points=check and check["points"])


# -- page 08 ----------------------------------------------------------------------------------------
PAPER_TABLE_III = {"gpt2": "124M", "gpt2-medium": "355M", "gpt2-large": "774M", "gpt2-xl": "1.5B"}
"""The paper's Table III: the size of each GPT-2."""
GPT2_SHOWN = {"gpt2": "GPT-2", "gpt2-medium": "GPT-2 Medium", "gpt2-large": "GPT-2 Large", "gpt2-xl": "GPT-2 XL"}


def backbone_parameters(name: str, n_layers: int | None = None) -> tuple[int, int]:
    """A backbone's parameters (cut to ``n_layers``), counted without weights: all of them, as the
    paper's Table III counts, and those of its token-embedding table, which a DT never reads."""
    import torch
    from transformers import AutoModel

    from ..learn.backbones import backbone_config
    from ..learn.crdt import TOKEN_EMBEDDINGS
    cfg = backbone_config(name)
    if n_layers:
        cfg.num_hidden_layers = n_layers
    with torch.device("meta"):
        named = list(AutoModel.from_config(cfg).named_parameters())
    return (sum(p.numel() for _, p in named),
            sum(p.numel() for n, p in named if n.endswith(TOKEN_EMBEDDINGS)))


def describe(name: str, n_layers: int | None = None) -> dict[str, Any]:
    """A backbone's configuration (cut to ``n_layers``) as a row of page 08's table, its parameters
    counted without weights."""
    from ..learn.backbones import backbone_config, weights_available
    cfg = backbone_config(name)
    if n_layers:
        cfg.num_hidden_layers = n_layers
    n, table = backbone_parameters(name, n_layers)
    # a truncation the book trains is counted as the DT uses it: without the token-embedding table it never reads
    used = n - table if n_layers else n
    return {"#params, ours": f"{used / 1e6:.1f}M" if n_layers else f"{n / 1e6:.0f}M", "#layers": cfg.num_hidden_layers, "hidden size": cfg.hidden_size,
            "#heads": cfg.num_attention_heads, "weights here": "yes" if weights_available(name) else "no"}


def smollm2_words(n_layers: int) -> str:
    """A SmolLM2 cut to its first ``n_layers`` blocks, as page 08's legends name it."""
    return f"SmolLM2, {n_layers} layer{'s' * (n_layers != 1)}"


def legend_words(name: str) -> str:
    """A backbone of page 08's study as its legends and budget table name it: "smollm2:<L>" (the
    study's key) in :func:`smollm2_words`, any other as it is."""
    return smollm2_words(int(name.split(":")[1])) if name.startswith("smollm2:") else name


@dataclass
class ContextStudy:
    """Page 08: LLM-CRDT at each context length K on each backbone depth."""
    profile: Any
    context_lens: list[int]
    layers: list[int]
    full_layers: int

    @cached_property
    def rows(self) -> dict[str, dict[str, Any]]:
        from ..learn.backbones import GPT2_NAMES
        rows = {name: {**describe(name), "#params, the paper": PAPER_TABLE_III[name]} for name in GPT2_NAMES}
        rows["smollm2 (embedded)"] = {**describe("smollm2"), "#params, the paper": "–"}
        rows |= {f"smollm2:{n}": {**describe("smollm2", n), "#params, the paper": "–"} for n in self.layers}
        return rows

    @cached_property
    def results(self) -> dict[tuple[str, int], list[dict]]:
        return studies.context_and_backbone(self.profile, self.context_lens, self.layers)

    @cached_property
    def summary(self) -> dict[tuple[str, int], dict]:
        return {key: ex.summarise({"llm_crdt": r})["llm_crdt"] for key, r in self.results.items()}

    @property
    def series(self) -> dict[str, dict[int, dict]]:
        names = list(dict.fromkeys(name for name, _ in self.summary))
        return {legend_words(name): {k: self.summary[(name, k)] for k in self.context_lens} for name in names}

    @property
    def used(self) -> list[str]:
        return sorted({r[0]["info"]["backbone"]["name"] for r in self.results.values()})

    @cached_property
    def check(self) -> dict | None:
        prof = self.profile
        return (studies.budget_checks(studies.context_points(prof, self.context_lens, self.layers),
                                      {k: {"llm_crdt": r} for k, r in self.results.items()},
                                      lambda k: f"K = {k[1]} ({legend_words(k[0])})") if studies.checked(prof, "context") else None)


def context_study(prof, context_lens: list[int] | None = None, layers: list[int] | None = None) -> ContextStudy:
    """Check page 08's parameters; the models are trained when the page first shows them."""
    from ..checks import check_int
    from ..learn.backbones import backbone_config
    sc = studies.study_config(prof)
    context_lens = list(sc.context_lens if context_lens is None else context_lens)
    layers = list(sc.backbone_layers if layers is None else layers)
    full_layers = backbone_config("smollm2").num_hidden_layers
    for i, k in enumerate(context_lens):
        check_int(f"context_lens[{i}]", k, 1, prof.system.horizon)
    for i, n in enumerate(layers):
        check_int(f"layers[{i}]", n, 1, full_layers)
    return ContextStudy(prof, context_lens, layers, full_layers)


def backbone_words(key: str) -> str:
    """A row of page 08's backbone table in words: a truncation is pre-trained, frozen and LoRA-adapted in
    the LLM-CRDT this page trains, not trained whole (review 8, B-12)."""
    from ..learn.backbones import backbone_config
    if key in GPT2_SHOWN or key == "smollm2 (embedded)":
        return GPT2_SHOWN.get(key) or "SmolLM2-135M (embedded)"
    depth = pages.first_layers_words([int(key.split(':')[1])], backbone_config("smollm2").num_hidden_layers)
    return f"SmolLM2, {depth}: pre-trained, frozen and LoRA-adapted in this page's LLM-CRDT"


def backbones_table(c: ContextStudy) -> Table:
    return Table({backbone_words(k): v for k, v in c.rows.items()}, index="backbone",
                 caption="The backbones: the paper's GPT-2 family (its Table III) beside the configurations here, the "
                         "SmolLM2 backbone this book embeds, and the truncations of it this page trains. A whole "
                         "model's count (the GPT-2 family's, the embedded SmolLM2's) includes its token-embedding "
                         "table, as Table III's does; a truncation's leaves it out, since the decision transformer "
                         "feeds its own embeddings and never reads it.",
                 name="p08-backbones")


def depth_text(c: ContextStudy) -> Text:
    cut = {n: backbone_parameters("smollm2", n) for n in c.layers}
    table = next(iter(cut.values()))[1]
    t = PAPER_TABLE_III
    return Text(f"This page's size axis is not the paper's. Each GPT-2 of the paper's Table III "
                f"({t['gpt2']}–{t['gpt2-xl']}) is a model pre-trained whole at its size. SmolLM2-135M cut to its first "
                + " or ".join(f"{'layer' if n == 1 else f'{n} layers'} ({(cut[n][0] - cut[n][1]) / 1e6:.1f}M parameters)"
                              for n in c.layers)
                + f" of its {c.full_layers} layers (not counting its token-embedding table of {table / 1e6:.1f}M, which the DT "
                "never reads: it feeds the backbone its own tokens) is not a "
                "pre-trained model of that size: its layers were trained as the bottom of a deeper network whose upper "
                "layers are dropped here, so a deeper cut adds pre-trained layers, never the scale of pre-training. The "
                "paper's claim about larger backbones is therefore approached here by depth only.")


def context_figure(c: ContextStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import NUDGE, nudged_words, plot_sweep
    series = c.series
    reds = plt.get_cmap("Reds")
    styles = {s: {"color": reds(0.45 + 0.55 * i / max(1, len(series) - 1)), "marker": "*o^sD"[i % 5]}
              for i, s in enumerate(series)}
    fig, ax = plt.subplots(figsize=(6, 3.8))
    plot_sweep(ax, series, "context length $K$", styles=styles, dodge=NUDGE)
    return Figure(fig, "p08-context",
                  "Comparison of different LLMs (the paper's Fig. 8): LLM-CRDT's energy efficiency against the context "
                  "length $K$, one line per backbone (the darker, the deeper). "
                  f"{pages.intervals(c.profile, study='context', what='error bars')} {nudged_words('backbones')}")


def context_table(c: ContextStudy) -> Table:
    return Table({f"K = {k}": {name: s[k]["mean"] for name, s in c.series.items()} for k in c.context_lens}, index="context",
                 caption="The means of {numref}`fig-p08-context` (MB/J)." + main_context_words(c), name="p08-context")


def main_context_words(c: ContextStudy) -> str:
    """Which entry holds the main comparison's own models (:func:`main_point`, as page 07 finds its rank; review 15,
    B15-11): the backbone depth and context length the profile's LLM-CRDT flies, where the study runs at the main
    comparison's budgets and seeds; "" where no point of the study is it."""
    main = main_point(c.profile, studies.context_points(c.profile, c.context_lens, c.layers), "context")
    if main is None:
        return ""
    name, k = main
    return (f" Its {legend_words(name)} entry at K = {k} is the main comparison's LLM-CRDT ({{numref}}`tbl-p03-methods`): "
            "the same models, this profile's own backbone and context length.")


def used_text(c: ContextStudy) -> Text:
    from ..learn.backbones import GPT2_NAMES, weights_available
    present = [GPT2_SHOWN[n] for n in GPT2_NAMES if weights_available(n)]
    return Text(f"Backbones trained on this page: "
                f"{', '.join({'smollm2': 'SmolLM2-135M-Instruct'}.get(u, u) for u in c.used)}, truncated to "
                f"{', '.join(map(str, c.layers))} layers. GPT-2 weights present: {', '.join(present) or 'none'}.")


def context_budget_table(c: ContextStudy):
    return pages.budget_view(c.check, studies.study_overrides(c.profile, "context"), "p08-budgets", point="",
                             episodes=pages.check_episode_words(c.profile))


def context_results(c: ContextStudy) -> ContextBackboneResults:
    """What page 08 writes for the claims page and the tests."""
    summary, check = c.summary, c.check
    return ContextBackboneResults(
        context_lens=c.context_lens, layers=c.layers, backbones=c.rows, used=c.used,
        efficiency={f"{name}|{k}": summary[(name, k)] for (name, k) in summary},
        smollm2=[{"layers": int(name.split(":")[1]), "context_len": int(k), **summary[(name, k)]}
                 for (name, k) in summary if name.startswith("smollm2:")],
        budget_check=check and check["methods"], budget_check_points=check and check["points"])


def backbone_once_words(backbone: str) -> str:
    """What building a model with ``backbone`` pays once (a model's train time holds its building,
    :func:`~.offline_comparison.train_time_words`): SmolLM2's conversion from its GGUF file
    (:func:`~uavdc_core.learn.backbones.smollm2_folder`, a cache entry), done before a pool starts
    (:func:`~uavdc_core.pipeline.experiments.convert_backbones`), and each process's check of it (review 16, B16-8)."""
    from ..learn.backbones import SMOLLM2
    # one level of brackets: the caption that holds these words is itself inside one (review 22, B22-3)
    return (" (building holds loading the backbone: a build converts the pre-trained SmolLM2 once, before its pool of "
            "jobs starts, or inside the first job that needs it where the build runs in one process; each process then "
            "checks that copy once, in its first such job)" if backbone == SMOLLM2 else "")


def layer_words(n: int) -> str:
    """A depth in words: "1 layer", "2 layers"."""
    return f"{n} layer{'s' * (n != 1)}"


def summary_words(pairs: list[tuple[dict, dict]], where: list[str], every: str) -> str:
    """The closing of a family of comparisons (each pair a, b): first each pair's outcome as the claims page
    reads it (:func:`~.rules.outcome`, paired by seed where both carry per-seed values), then the ratio of
    the means only "by the means" (:data:`~.study_pages.MEAN_SIDE`): "paired by seed: undecided at every
    depth; by the means higher at every depth". Review 16, B16-9: page 08 concluded "by the means every
    depth improves" where every paired interval was undecided; the means are never the conclusion."""
    from .rules import outcome, paired_difference
    from .study_pages import MEAN_SIDE, mean_side
    from .verdicts import WORD

    def each(words: list[str]) -> str:
        return f"{words[0]} at every {every}" if len(set(words)) == 1 else ", ".join(map(" ".join, zip(words, where)))
    how = ("paired by seed" if all(paired_difference(a, b) for a, b in pairs) else
           "by the 95 % intervals (not every pair has per-seed values)")
    means = [MEAN_SIDE[mean_side(100 * (a["mean"] / b["mean"] - 1)) if b["mean"] > 0 else int(np.sign(a["mean"] - b["mean"]))]
             for a, b in pairs]
    return f"{how}: {each([WORD[outcome(a, b)] for a, b in pairs])}; by the means {each(means)}"


def context_found(res: dict) -> str:
    """Page 08's closing words beyond its two claim rows (``res``, its results as a dict): how each
    depth's LLM-CRDT moves from the shortest to the longest context, and whether the deeper backbone is
    the higher at every K, by the means and paired by training seed (each seed's model at both settings
    on the same episodes, :func:`~.claim_words.paired_words`), which says where the seeds disagree; each
    family closes on its paired outcomes, the means after them (:func:`summary_words`, review 16, B16-9)."""
    from .claim_words import paired_words
    from .rules import sides_words
    points = {(int(v["layers"]), int(v["context_len"])): v for v in res.get("smollm2") or []}
    eff = {k: v["mean"] for k, v in points.items()}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    if len(ks) < 2 and len(layers) < 2:
        return ""
    pct = lambda a, b: pages.minus(f"{100 * (a / b - 1):+.1f} %") if b > 0 else "–"  # noqa: E731

    def paired(a, b, name):  # "; K = 5 − K = 3 paired +0.083 ± 1.140 MB/J, per seed −0.007, +0.173; above on 1 of 2 …"
        words, d = paired_words(points[a], points[b], name)
        sides = sides_words(points[a], points[b])   # the one per-seed rule: a 4.7 % dip is level, not a disagreement
        return "" if d is None else f"; {words}" + (f"; {sides}" if sides else "")
    parts, longer, depths = [], [], []
    k0, k1 = ks[0], ks[-1]
    for n in layers:
        if (n, k0) in eff and (n, k1) in eff and k0 != k1:
            a, b = eff[(n, k0)], eff[(n, k1)]
            parts.append(f"with {smollm2_words(n)}, from {a:.3f} at K = {k0} to {b:.3f} at K = {k1} ({pct(b, a)}"
                         f"{paired((n, k1), (n, k0), f'K = {k1} − K = {k0}')})")
            longer.append(((points[(n, k1)], points[(n, k0)]), f"with {layer_words(n)}"))
    words = ("By the means over training seeds (MB/J; paired by seed where the seeds' values are recorded), LLM-CRDT goes "
             + "; ".join(parts) + f". K = {k1} against K = {k0}, "
             + summary_words(*map(list, zip(*longer)), "depth") + "." if parts else "")
    if len(layers) > 1:
        deep, shallow = layers[-1], layers[0]
        at = [k for k in ks if (deep, k) in eff and (shallow, k) in eff]
        depths = [((points[(deep, k)], points[(shallow, k)]), f"at K = {k}") for k in at]

        def vs(k: int) -> str:
            p = paired((deep, k), (shallow, k), f"{layer_words(deep)} − {layer_words(shallow)}")
            return f"{pct(eff[(deep, k)], eff[(shallow, k)])} at K = {k}" + (f" ({p.removeprefix('; ')})" if p else "")
        words += (f" {smollm2_words(deep)} against {smollm2_words(shallow)}: " + ", ".join(map(vs, at))
                  + (f". {layer_words(deep).capitalize()} against {layer_words(shallow)}, "
                     + summary_words(*map(list, zip(*depths)), "K") + "." if depths else "."))
    return words.strip()
