"""What each page of the book says about itself: which figure or table of the paper it reproduces,
and the banner that opens it (the profile, the seeds and episodes behind every interval).

The banner is generated from the profile the page ran with, never typed, so a smoke build says
it is a smoke build and a page run with overrides says so.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

__all__ = ["REPRODUCES", "banner"]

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

_STUDIES = ("04_", "05_", "06_", "07_", "08_")


def banner(page: str, prof: Any):
    """The page's opening admonition (rendered by the book as a MyST note)."""
    from IPython.display import Markdown

    from .studies import study_config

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
    kind = "note"
    if prof.name == "smoke":
        kind = "warning"
        lines += ["", "**Smoke profile:** toy budgets that only check that the page runs. Its numbers mean "
                      "nothing about the methods."]
    body = "\n".join(lines)
    return Markdown(f":::{{admonition}} {item} — {prof.name} profile\n:class: {kind}\n{body}\n:::\n")
