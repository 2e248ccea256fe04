"""The one validator: every config field's rule is declared once and every error names the field
as a profile writes it."""
import dataclasses

import pytest

from uavdc_core.learn.agents import BehaviourConfig
from uavdc_core.learn.baselines import BaselineConfig
from uavdc_core.checks import Checked, choice, integer, number, seq
from uavdc_core.sim.config import SystemConfig
from uavdc_core.learn.crdt import DTConfig
from uavdc_core.pipeline.datasets import DatasetConfig
from uavdc_core.pipeline.experiments import Job
from uavdc_core.profiles import EvaluationConfig
from uavdc_core.pipeline.studies import StudyConfig

CONFIGS = [SystemConfig, BehaviourConfig, BaselineConfig, DTConfig, DatasetConfig, EvaluationConfig,
           StudyConfig]


def _bad_value(rule):
    """A value the rule must refuse."""
    return {"int": 2.5, "number": "fast", "flag": "yes", "choice": "no-such-choice", "text": "",
            "seq": []}[rule.kind]


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_every_ruled_field_refuses_a_bad_value_naming_section_and_field(cls):
    ruled = [f for f in dataclasses.fields(cls) if f.metadata.get("rule") is not None]
    assert len(ruled) >= 4, f"{cls.__name__} declares its checks beside its fields"
    for f in ruled:
        with pytest.raises(ValueError, match=rf"^{cls.SECTION}\.{f.name} must be .*, got "):
            cls(**{f.name: _bad_value(f.metadata["rule"])})


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_defaults_pass_and_replace_checks_again(cls):
    cfg = cls()
    assert isinstance(cfg, Checked)
    with pytest.raises(ValueError, match=rf"{cls.SECTION} has no field\(s\) \['no_such_field'\]"):
        cfg.replace(no_such_field=1)


def test_bounds_are_enforced_with_their_openness():
    assert integer(1).accepts(1) and not integer(1).accepts(0) and not integer(1).accepts(True)
    assert number(0, 1, high_open=True).accepts(0.0) and not number(0, 1, high_open=True).accepts(1.0)
    assert not number(0, low_open=True).accepts(0) and not number().accepts(float("nan"))
    assert integer(0, also=("full",)).accepts("full") and not integer(0, also=("full",)).accepts("half")
    assert seq(choice("a", "b")).accepts(["a"]) and not seq(choice("a", "b")).accepts(["a", "c"])
    assert number(optional=True).accepts(None) and not number().accepts(None)


def test_gamma_means_the_same_in_every_learner():
    for cls in (BehaviourConfig, BaselineConfig, DTConfig):
        with pytest.raises(ValueError, match=rf"{cls.SECTION}\.gamma must be a number in \[0, 1\)"):
            cls(gamma=1.0)
        assert cls(gamma=0.0).gamma == 0.0


def test_cross_field_checks_and_lists_become_tuples():
    with pytest.raises(ValueError, match=r"evaluation\.curve_episodes must lie in \[0, episodes=3\]"):
        EvaluationConfig(episodes=3, curve_episodes=4)
    with pytest.raises(ValueError, match=r"system\.start_xy must be a point inside"):
        SystemConfig(start_xy=(2000.0, 0.0))
    assert StudyConfig(seeds=[0, 1]).seeds == (0, 1)
    with pytest.raises(ValueError, match=r"^method must be one of"):
        Job("ppo")
