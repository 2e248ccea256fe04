"""Review 14 of the built book, the claims rows: LLM-CRDT − LLM-DT in the main rows gives its per-seed
reading beside its interval, as the dataset-share row does (B14-4); the lists of means carry their
unit (B14-7)."""
from __future__ import annotations

from claim_records import BEATS, LORA, claim_rows, main_page, seeds




def _main(tmp_path, monkeypatch):
    crdt, lldt = seeds(1.30, 1.02), seeds(1.00, 1.00)   # +30 % on seed 0, +2 % (level) on seed 1
    page = main_page(llm_crdt=crdt, llm_dt=lldt)
    page["paired"] = {"llm_crdt-llm_dt": seeds(0.30, 0.02)}
    return claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": page})


def test_both_main_rows_give_the_critics_difference_with_its_seeds(tmp_path, monkeypatch):
    rows = _main(tmp_path, monkeypatch)
    critic = next(r for c, r in rows.items() if c.startswith("Critic regularisation"))
    for row in (rows[BEATS], critic):
        assert "LLM-CRDT − LLM-DT paired +0.160 ± 1.779 MB/J: undecided, per seed +30.0 %, +2.0 %: above on 1 of 2 " \
               "seeds (one seed level, its own gain inside ±5 %: +2.0 %)" in row.ours, row.ours


def test_the_main_rows_means_carry_their_unit(tmp_path, monkeypatch):
    ours = _main(tmp_path, monkeypatch)[BEATS].ours
    assert ours.startswith("LLM-CRDT 1.160 ± 1.779 vs the strongest other method (TD3) 1.050 ± 0.635 MB/J, "), ours


def test_the_lora_rows_means_carry_their_unit(tmp_path, monkeypatch):
    from claim_records import SECTIONS
    page = {"efficiency": {"0": seeds(0.2, 0.3), "4": seeds(0.25, 0.3), "full": seeds(0.1, 0.05)},
            "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": SECTIONS}
    ours = claim_rows(tmp_path, monkeypatch, {"07_lora_rank": page})[LORA].ours
    assert ours.startswith("r = 0: 0.250 ± 0.635, r = 4: 0.275 ± 0.318, full fine-tuning: 0.075 ± 0.318 MB/J;"), ours
