"""The knobs of DT, LLM-DT and LLM-CRDT (Section V of the paper), and what tells the three apart.

A method is a registered :class:`DTMethod`, not a string to compare: whether its backbone is the
pre-trained LLM, and whether twin critics regularise it (eq. 25), are its fields.
"""
from __future__ import annotations

from dataclasses import dataclass
from ...checks import Checked, choice, flag, integer, number, spec, text
from ...provenance import PRECISIONS, resolve_precision

__all__ = ["DTMethod", "DT_METHODS", "METHODS", "LAM_MODES", "LR_SCHEDULES", "DTConfig", "dt_method"]


@dataclass(frozen=True)
class DTMethod:
    """One of the three decision transformers of the comparison."""

    name: str
    pretrained: bool
    """The backbone holds the LLM's pre-trained weights, adapted by LoRA (``lora_rank``); otherwise
    the same architecture starts from random weights and trains in full."""
    regularised: bool
    """Twin critics learn n-step TD targets (eqs. 23-24) and pull the DT's actions (eq. 25)."""


DT_METHODS = {m.name: m for m in (
    DTMethod("dt", pretrained=False, regularised=False),
    DTMethod("llm_dt", pretrained=True, regularised=False),
    DTMethod("llm_crdt", pretrained=True, regularised=True),
)}
METHODS = tuple(DT_METHODS)
LAM_MODES = ("literal", "normalised")
LR_SCHEDULES = ("constant", "cosine")


def dt_method(name: str) -> DTMethod:
    """The registered method ``name``, or an error naming the allowed ones."""
    if name not in DT_METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {name!r}")
    return DT_METHODS[name]


@dataclass(frozen=True)
class DTConfig(Checked):
    """Knobs of the decision transformers; defaults are the paper's (Section V)."""

    SECTION = "dt"

    backbone: str = spec("smollm2", text())
    """'smollm2' (embedded), 'gpt2' ... 'gpt2-xl' (the paper uses gpt2; needs local weights),
    'random[:name]' or a folder. Method 'dt' always uses this architecture with random weights."""
    n_layers: int | None = spec(None, integer(1, optional=True))
    """Keep the first n_layers transformer blocks (None: all)."""
    lora_rank: int | str = spec(16, integer(0, also=("full",)))
    """LoRA rank r; 0 = frozen backbone, no adapters; 'full' = full fine-tuning. Ignored by 'dt'."""
    lora_alpha: float = spec(32.0, number(0, low_open=True))
    """LoRA scaling alpha (W + alpha / r B A)."""
    context_len: int = spec(20, integer(1))
    """Context length K (steps; the backbone sees 3K tokens)."""
    batch_size: int = spec(128, integer(1))
    """Segments per batch B."""
    steps: int = spec(8000, integer(1))
    """Gradient steps (1000 epochs x E / B = 1000 / 128 batches)."""
    lr: float = spec(1e-5, number(0, low_open=True))
    """AdamW learning rate of the DT (encoder, decoder and, unless lr_backbone, the backbone part)."""
    lr_backbone: float | None = spec(None, number(0, low_open=True, optional=True))
    """Separate learning rate of the trainable backbone part (LoRA adapters or all weights)."""
    critic_lr: float = spec(1e-5, number(0, low_open=True))
    """AdamW learning rate of the critics."""
    weight_decay: float = spec(1e-4, number(0))
    """AdamW weight decay of the DT (the critics use none)."""
    grad_clip: float = spec(0.25, number(0, low_open=True))
    """Clip the global gradient norm of each optimiser's parameters (the original DT's 0.25)."""
    warmup_steps: int = spec(0, integer(0))
    """Linear learning-rate warm-up of the DT."""
    lr_schedule: str = spec("constant", choice(*LR_SCHEDULES))
    """After the warm-up: 'constant', or 'cosine' down to ``lr_final`` times the rate at the last
    step (:func:`~.learner.lr_factor`)."""
    lr_final: float = spec(0.1, number(0, 1))
    """The cosine schedule's last learning rate, as a fraction of ``lr`` (and of ``lr_backbone``)."""
    gamma: float = spec(0.99, number(0, 1, high_open=True))
    """Discount of the n-step TD target, eq. (23)."""
    rho: float = spec(0.005, number(0, 1, low_open=True))
    """Soft-update coefficient, eq. (26)."""
    lam: float = spec(1.0, number(0))
    """Weight lambda of the critic term in eq. (25)."""
    lam_mode: str = spec("literal", choice(*LAM_MODES))
    """'literal': L_DT - lambda mean Q (eq. 25); 'normalised': the Q term divided by the detached
    mean |Q|, as TD3+BC and QT do, so lambda is scale free."""
    critic_hidden: int = spec(512, integer(1))
    critic_layers: int = spec(3, integer(1))
    critic_warmup: int = spec(0, integer(0))
    """Critic steps before the joint phase of Algorithm 2: Q_phi1 and Q_phi2 regress onto the data's
    discounted returns (a Monte-Carlo evaluation of the data's actions, no DT pass), and the target
    critics start from them. 0: the paper's critics start from their random initialisation."""
    critic_updates: int = spec(1, integer(1))
    """Critic gradient steps (eq. 24) per DT step, on the same window and its targets."""
    critic_precision: str = spec("same", choice("same", "fp32"))
    """'same': the critics run under the DT's precision; 'fp32': always in fp32 (they are small MLPs,
    and bf16 values near Q = 0.03 lie 1-2e-4 apart, the size of one action's effect on a slot)."""
    n_critics: int = spec(2, integer(2))
    """Critics in the ensemble. The TD target of eq. (23) bootstraps from the minimum over all of
    them, and eq. (25) reads Q_phi1. Departure above 2: pessimism over a larger ensemble, as SAC-N
    and EDAC use it (issue 33). 2: the paper's twin critics."""
    critic_cql: float = spec(0.0, number(0))
    """Departure (issue 33): the weight alpha of a conservative penalty on actions away from the
    data (CQL(H), Kumar et al. 2020). Eq. (24) of each critic gains alpha (logsumexp_j Q(s, a_j) -
    Q(s, a)), over ``cql_samples`` actions a_j drawn uniformly in the action box, in the critics'
    units. It lowers Q where the data does not hold it, so that an argmax near the data's actions
    stays near them. 0: the paper's critics."""
    cql_samples: int = spec(10, integer(1))
    """The uniform actions a state's penalty term draws (``critic_cql`` > 0)."""
    critic_reward_scale: float = spec(1.0, number(0, low_open=True))
    """The critics learn Q of the rewards times this factor; every Q reported is divided back. With
    ``lam_mode: normalised`` the DT's loss does not see the factor, only the critics' optimiser does."""
    ema: float = spec(0.0, number(0, 1, high_open=True))
    """Decay of a moving average of the trainable weights (Polyak averaging, as the target DT of
    eq. (26) averages the DT), ramped in as min(ema, (1 + t) / (10 + t)) at step t. The averaged
    weights are the ones evaluated on the curve, kept at half the budget and saved: a constant
    learning rate leaves the last iterate jumping between checkpoints. 0: the last iterate (the paper)."""
    rtg_scale: float | None = spec(None, number(0, low_open=True, optional=True))
    """R^ is divided by it before the encoder; None = the largest return in the dataset."""
    target_return: float | None = spec(None, number(optional=True))
    """R^_1 at inference; None = the largest return in the training dataset."""
    eval_every: int = spec(0, integer(0))
    """Call eval_fn every eval_every steps (0: only at the end)."""
    device: str = spec("auto", text())
    """'auto' (cuda when available), 'cpu', 'cuda', ..."""
    precision: str = spec("fp32", choice(*PRECISIONS))
    """'fp32', 'bf16' (forward and backward under torch.autocast: bfloat16 matmuls, fp32 master
    weights and optimiser state, in training and in the controller) or 'auto': bf16 where the
    device computes it natively, fp32 elsewhere (:func:`uavdc_core.provenance.resolve_precision`).
    'auto' is resolved when the config is made, so a job's key and record hold the precision
    that ran."""
    compile: bool = spec(False, flag())
    """Compile the DT's training forward (and with it its backward) and the critics with
    ``torch.compile`` (:func:`~..torch_support.compiled`). The controller, which flies one slot at a
    time, stays eager."""
    torch_threads: int = spec(1, integer(1))
    """torch threads of the job (part of its key: results depend on the thread count)."""

    # Fields only some methods read: the others' cache keys leave them out, so changing one
    # (say lam) retrains only the methods that use it. A field not listed here counts for all.
    ONLY = {**dict.fromkeys(("lam", "lam_mode", "critic_lr", "critic_hidden", "critic_layers", "gamma", "rho",
                             "critic_warmup", "critic_updates", "critic_precision", "critic_reward_scale",
                             "n_critics", "critic_cql", "cql_samples"),
                            ("llm_crdt",)),
            "lora_rank": ("llm_dt", "llm_crdt"), "lora_alpha": ("llm_dt", "llm_crdt")}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.precision == "auto":
            object.__setattr__(self, "precision", resolve_precision("auto", self.device))
