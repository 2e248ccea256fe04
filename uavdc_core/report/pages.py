"""What each page of the book says about itself: which figure or table of the paper it reproduces,
and the banner that opens it (the profile, the seeds and episodes behind every interval).

The banner is generated from the profile the page ran with, never typed, so a smoke build says
it is a smoke build and a page run with overrides says so.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

__all__ = ["REPRODUCES", "TITLES", "banner", "setup", "figure", "intervals", "doc_link", "TABLE1", "table1", "describe_backbone", "fmt_ci", "overrides_table"]

# The paper's numbering, counted from its source: page -> (figure or table, the words of its caption).
REPRODUCES: dict[str, tuple[str, str]] = {
    "01_system_model": ("Table I and Algorithm 1", "System Parameters; Optimal Device Selection and RB Allocation"),
    "02_behaviour_policies": ("Fig. 6 (a)", "Learning performance of the behavior policy used to generate the "
                                            "offline dataset"),
    "03_offline_comparison": ("Fig. 4 (a)–(b)", "Comparison of learning performance for offline RL approaches"),
    "04_system_settings_n_devices": ("Fig. 5 (a)", "The number of IoT devices N"),
    "04_system_settings_d_max": ("Fig. 5 (b)", "The maximum data amount of devices D_max"),
    "04_system_settings_omega_max": ("Fig. 5 (c)", "The maximum azimuth angle of the UAV ω_max"),
    "04_system_settings_height": ("Fig. 5 (d)", "The flight height of the UAV H"),
    "05_dataset_quality": ("Fig. 6 (b)–(c)", "Effect of dataset quality; Effects of training data quantity"),
    "06_scheduler_comparison": ("Fig. 7", "Comparison of device selection and resource allocation approaches"),
    "07_lora_rank": ("Table II", "Effect of LoRA Adapter Rank"),
    "08_context_and_backbone": ("Fig. 8 and Table III", "Comparison of different LLMs; the context length"),
    "09_claims": ("the claims", "its abstract and Section V, each beside what this build measured"),
}

# Short titles of the pages, for links from the intro, the claims and the reproducibility page.
TITLES: dict[str, str] = {
    "01_system_model": "The system model and the optimal scheduler",
    "02_behaviour_policies": "Behaviour policies and the MLP baselines",
    "03_offline_comparison": "The offline comparison",
    "04_system_settings_n_devices": "System settings: the number of devices",
    "04_system_settings_d_max": "System settings: the maximum data amount",
    "04_system_settings_omega_max": "System settings: the maximum azimuth angle",
    "04_system_settings_height": "System settings: the flight height",
    "05_dataset_quality": "Dataset quality and quantity",
    "06_scheduler_comparison": "Device selection and RB allocation",
    "07_lora_rank": "The LoRA rank",
    "08_context_and_backbone": "Context length and backbone size",
    "09_claims": "Which of the paper's claims held",
}

_STUDIES = ("04_", "05_", "06_", "07_", "08_")


def doc_link(page: str, text: str | None = None) -> str:
    """A MyST link to a page of the book (absolute, so it works from every page)."""
    return f"{{doc}}`{text or TITLES.get(page, page)} </generated/{page}>`"


def setup() -> None:
    """The look shared by every page: sharp (SVG) figures and one set of matplotlib defaults."""
    import matplotlib as mpl
    from matplotlib_inline.backend_inline import set_matplotlib_formats

    set_matplotlib_formats("svg")
    mpl.rcParams.update({"figure.dpi": 100, "savefig.bbox": "tight", "font.size": 10, "axes.titlesize": 10,
                         "axes.labelsize": 10, "legend.fontsize": 8, "xtick.labelsize": 9, "ytick.labelsize": 9,
                         "axes.grid": True, "grid.alpha": 0.3, "svg.fonttype": "path"})


def figure(fig, name: str, caption: str):
    """Glue ``fig`` under ``name`` and return the numbered, captioned figure that shows it (label
    ``fig-<name>``, for ``{numref}`` references). The figure is closed, so it is not drawn twice."""
    import matplotlib.pyplot as plt
    from IPython.display import Markdown
    from myst_nb import glue

    glue(name, fig, display=False)
    plt.close(fig)
    return Markdown(f"::::{{glue:figure}} {name}\n:name: fig-{name}\n\n{caption.strip()}\n::::\n")


def intervals(prof: Any, study: bool = False, what: str = "bars", kind: str = "ci") -> str:
    """The sentence a caption needs: how many seeds, how many episodes, what the interval is.

    :param what: what draws the interval ("error bars", "band").
    :param kind: ``"ci"`` (95 % confidence interval over training seeds, clipped at zero) or
        ``"range"`` (smallest to largest training seed).
    """
    from ..pipeline.studies import study_config

    ev = prof.evaluation
    seeds = list(study_config(prof).seeds) if study else list(ev.train_seeds)
    n = len(seeds)
    spread = (f"95 % confidence interval over the {n} training seeds, clipped at zero" if kind == "ci"
              else f"the range from the lowest to the highest of the {n} training seeds")
    interval = f"{what}: {spread}" if n > 1 else f"one training seed ({seeds[0]}), so no interval"
    return (f"Each point is the mean over {n} training seed{'s' * (n > 1)} of the return on "
            f"{ev.episodes} fixed evaluation episodes; {interval}.")


def describe_backbone(info: dict) -> str:
    """A backbone's record (``info["backbone"]`` of a trained model) in words."""
    name = {"smollm2": "SmolLM2-135M-Instruct"}.get(info.get("name"), info.get("name"))
    kind = "pre-trained" if info.get("pretrained") else "randomly initialised"
    depth = (f"its first {info['n_layers']} of {info['n_layers_full']} layers" if info.get("n_layers_full")
             and info.get("n_layers") != info.get("n_layers_full") else f"all {info.get('n_layers')} layers")
    src = f", weights from {info['source']}" if info.get("source") else ""
    return f"{name} ({info.get('family', '')}, {kind}), {depth}, hidden size {info.get('hidden')}{src}"


def fmt_ci(s: dict | None, digits: int = 3) -> str:
    """``mean ± half-width`` of a summary, or the mean and "one seed" when the interval is unknown."""
    if not s:
        return "–"
    ci = s.get("ci95")
    known = ci is not None and ci == ci
    return f"{s['mean']:.{digits}f}" + (f" ± {ci:.{digits}f}" if known else " (one seed: no interval)")


def overrides_table(overrides: dict, name: str):
    """The study budgets (the profile's ``studies.overrides``) as a numbered table."""
    from IPython.display import Markdown
    if not overrides:
        return Markdown("The studies run at the main comparison's budgets (no `studies.overrides`).")
    from ..pipeline.experiments import LABELS

    def words(key: str) -> str:  # "baselines.sac_n.steps" -> "baselines › SAC-N › steps"
        section, *rest = key.split(".")
        return " › ".join([{"dt": "DT family"}.get(section, section)]
                          + [LABELS.get(part, part.replace("_", " ")) for part in rest])

    lines = ["| setting (profile section › method › field) | study value |", "|:--|--:|"]
    lines += [f"| {words(k)} | {v} |" for k, v in overrides.items()]
    body = "\n".join(lines)
    return Markdown(f":::{{table}} The study budgets of this profile (`studies.overrides`): they replace the main "
                    f"comparison's settings for every model of this page.\n:name: tbl-{name}\n:align: left\n\n{body}\n:::\n")


# Table I of the paper (System Parameters): field of SystemConfig -> (symbol, unit). Its values are
# read from SystemConfig's defaults (the paper's) and from the profile (this build).
TABLE1: dict[str, tuple[str, str]] = {
    "n_devices": ("$N$", ""), "height": ("$H$", "m"), "v_max": ("$V_{\\max}$", "m/s"),
    "path_loss_exp": ("$\\iota$", ""), "kappa": ("$\\kappa$", ""), "los_a": ("$a$", ""), "los_b": ("$b$", ""),
    "g0_db": ("$g_0$", "dB"), "tx_power_w": ("$p_n$", "W"), "d_max": ("$D_{\\max}$", "MB"),
    "n_rbs": ("$M$", ""), "bandwidth_hz": ("$W$", "MHz"), "noise_dbm_hz": ("$N_0$", "dBm/Hz"),
    "omega_max": ("$\\omega_{\\max}$", "rad"), "horizon": ("$T$", "slots"), "slot_s": ("$\\delta$", "s"),
    "P1": ("$P_1$", "W"), "P2": ("$P_2$", "W"), "U_tip": ("$U_{\\rm tip}$", "m/s"), "v0": ("$v_0$", "m/s"),
    "d0": ("$d_0$", ""), "rho": ("$\\rho$", "kg/m³"), "solidity": ("$g$ (rotor solidity)", ""),
    "rotor_area": ("$A$", "m²"),
}
# Set in the text of Section V, or our assumptions where the paper is silent.
_OTHER: dict[str, tuple[str, str, str]] = {
    "x_max": ("$X_{\\max}$", "m", "Section V"), "y_max": ("$Y_{\\max}$", "m", "Section V"),
    "interference_dbm": ("mean $I_{m,t}$ per RB", "dBm", "our assumption"),
    "data_unit_bits": ("1 MB", "bits", "our assumption"), "start_xy": ("UAV start", "m", "our assumption"),
}


def _value(field: str, v: Any) -> str:
    if v is None:
        return "off"
    if field == "bandwidth_hz":
        v = v / 1e6
    if field == "data_unit_bits":
        return f"{v:,.0f}"
    if isinstance(v, tuple):
        return "(" + ", ".join(f"{x:g}" for x in v) + ")"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def table1(cfg: Any, name: str = "table1"):
    """Table I as the paper prints it (symbol, value, unit), the paper's value beside this build's,
    then the settings the paper gives in its text or leaves open."""
    from IPython.display import Markdown

    from ..sim.config import SystemConfig

    paper = SystemConfig()

    def rows(fields, source=None):
        out = []
        for f in fields:
            sym, unit = (fields[f][0], fields[f][1])
            ours, theirs = _value(f, getattr(cfg, f)), _value(f, getattr(paper, f))
            mark = "" if ours == theirs else " (differs)"
            if source and fields[f][2] == "our assumption":  # the paper gives no value: ours is the default
                theirs, mark = "not stated", ""
            out.append(f"| {sym} | {theirs} | {ours}{mark} | {unit or '–'} |"
                       + (f" {fields[f][2]} |" if source else ""))
        return out

    head = ["| symbol | the paper | this build | unit |", "|:--|--:|--:|:--|"]
    t1 = "\n".join(head + rows(TABLE1))
    head2 = ["| quantity | the paper | this build | unit | source |", "|:--|--:|--:|:--|:--|"]
    t2 = "\n".join(head2 + rows(_OTHER, source=True))
    return Markdown(f":::{{table}} Table I of the paper (System Parameters): its value beside the one this build "
                    f"ran with.\n:name: tbl-{name}\n:align: left\n\n{t1}\n:::\n\n"
                    f":::{{table}} The other settings of the system: from the text of Section V, or our "
                    f"assumptions where the paper leaves them open.\n:name: tbl-{name}-other\n:align: left\n\n"
                    f"{t2}\n:::\n")


def banner(page: str, prof: Any):
    """The page's opening admonition (rendered by the book as a MyST note)."""
    from IPython.display import Markdown

    from ..pipeline.studies import study_config

    if page not in REPRODUCES:
        raise ValueError(f"page must be one of {sorted(REPRODUCES)}, got {page!r}")
    item, caption = REPRODUCES[page]
    ev = prof.evaluation
    study = page.startswith(_STUDIES)
    seeds = list(study_config(prof).seeds) if study else list(ev.train_seeds)
    lines = [f"This page reproduces **{item}** of the paper: *{caption}*.", "",
             f"Built at profile **{prof.name}**"
             + (f" (results folder `{prof.results_name}`: other settings than the built-in profile)"
                if prof.results_name != prof.name else "")
             + f". Every learned method is trained with {len(seeds)} training seed{'s' * (len(seeds) > 1)} "
               f"({', '.join(map(str, seeds))}) and scored on {ev.episodes} fixed evaluation episodes; an "
               "interval is the 95 % confidence interval over training seeds (none from one seed)."]
    if study:
        lines += ["", "The studies run at smaller budgets than the main comparison (the profile's "
                      "`studies.overrides`) and have no budget check, so their models are not shown to be at "
                      "their plateau: the claims page does not judge their claims at this profile."]
        if page == "06_scheduler_comparison":
            lines += ["", "Its first figure is the exception: at Table I's system it flies the main comparison's "
                          "models (page 03, with their budget check), and the claims page judges the claim there."]
    kind = "note"
    if prof.name == "smoke":
        kind = "warning"
        lines += ["", "**Smoke profile:** toy budgets that only check that the page runs. Its numbers mean "
                      "nothing about the methods."]
    body = "\n".join(lines)
    return Markdown(f":::{{admonition}} {item} — {prof.name} profile\n:class: {kind}\n{body}\n:::\n")
