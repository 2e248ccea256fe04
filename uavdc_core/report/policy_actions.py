"""Page 03's §3.4, where the policies point: the deterministic actions of SAC-N, TD3+BC and BC on the SAC dataset's
states against the data's own (Table 3.4), and what SAC-N's last entropy says against its target, read in words."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words and tables from results; editing it retrains nothing (see cache.code_version)

import numpy as np

from . import pages
from .views import Table
from ..pipeline.comparison import MainComparison

__all__ = ["COMPONENTS", "SLOW", "slow_share", "actions_table", "actions_words", "entropy_words"]

COMPONENTS = ("heading a0", "speed a1", "flight time a2")
SLOW = -0.5
"""A speed a1 below this is a slow slot (a speed of −1 is zero), as Table 3.4's last column counts them."""


def slow_share(a: np.ndarray) -> float:
    """The share of actions ``a`` (rows of :data:`COMPONENTS`) that fly slowly, in %."""
    return 100 * float((a[:, 1] < SLOW).mean())


def actions_table(c: MainComparison) -> Table:
    n, first = c.n_states, c.profile.evaluation.train_seeds[0]
    return Table({name: {f"mean {k}": float(a[:, i].mean()) for i, k in enumerate(COMPONENTS)}
                  | {"share with speed a1 < −0.5 (%)": slow_share(a)}
                  for name, a in c.actions.items()},
                 index=f"actions on {n:,} dataset states", fmt={"share with speed a1 < −0.5 (%)": "{:.1f}"},
                 caption="Where the policies point: the mean of each action component (in [−1, 1]; a speed or flight "
                         f"time of −1 is zero, +1 the maximum) of the deterministic actions on {n:,} states of the "
                         f"seed-{first} SAC dataset, pooled over training seeds, against that dataset's own actions.",
                 name="p03-actions")


def entropy_words(entropy: float, target: float) -> str:
    """What SAC-N's last entropy says against its target (review 24, B24-6: the numbers stood unread)."""
    gap = entropy - target
    return (f"Its entropy lies {gap:.2f} above its target: the temperature has not brought it down, so its policy still "
            "spreads its actions widely. " if gap > 1 else
            "Its entropy lies within 1 of its target or below it: the temperature holds it where it aims. ")


def actions_words(actions: dict[str, np.ndarray]) -> str:
    """Table 3.4 read (review 24, B24-6): each policy's action component farthest from the dataset's, by its mean."""
    data = actions.get("SAC dataset")
    if data is None:
        return ""
    far = {k: max(range(len(COMPONENTS)), key=lambda i: abs(a[:, i].mean() - data[:, i].mean()))
           for k, a in actions.items() if k != "SAC dataset"}
    # the share of slow slots too: a mean can sit near the data's while the policy never flies slowly (review 25, B25-2)
    slow = {k: slow_share(a) for k, a in actions.items()}
    policies = [v for k, v in slow.items() if k != "SAC dataset"]
    return ("In {numref}`tbl-p03-actions`, the component each policy moves farthest from the data's own actions: " + "; ".join(
        f"{k}: mean {COMPONENTS[i]} {_signed(actions[k][:, i].mean())} against {_signed(data[:, i].mean())}"
        for k, i in far.items()) + f". The data fly slowly (speed a1 < −0.5) in {slow['SAC dataset']:.1f} % of their "
        f"actions, the policies in {min(policies):.1f} to {max(policies):.1f} %"
        + (": none keeps the data's slow slots. " if max(policies) < slow["SAC dataset"] / 2 else ". "))


def _signed(x: float) -> str:
    return pages.minus(f"{x:+.3f}")   # the number only: a method's name keeps its hyphen (SAC-N)
