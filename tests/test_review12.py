"""Review 12's findings: page 05's order of the means read by the ±5 % margin (B12-1) and the planner row
with its reading (B12-2), from synthetic records shaped like the smoke build's."""
from claim_records import seeds


def test_an_order_step_inside_the_margin_is_level_not_a_rank():
    from uavdc_core.report.dataset_words import order_words
    fam = {"llm_crdt": seeds(0.2495, 0.2496), "llm_dt": seeds(0.2494, 0.2495), "dt": seeds(0.05, 0.13)}
    words = order_words({"quality": {"sac": fam}})
    assert "LLM-CRDT 0.250 ≈ LLM-DT 0.249 > DT 0.090" in words
    assert "the paper's order by the means alone, except LLM-CRDT against LLM-DT, close by the means (less than 5 % apart)" in words
    fam["llm_dt"] = seeds(0.30, 0.31)                      # +22 %: a real step, the paper's order reversed
    words = order_words({"quality": {"sac": fam}})
    assert "LLM-DT 0.305 > LLM-CRDT 0.250" in words and "not the paper's" in words and "≈" not in words.split("(")[0]


def test_the_planner_row_reads_its_comparison():
    from uavdc_core.report.audit import planner_reading
    assert planner_reading(seeds(0.141, 0.358), seeds(0.4100, 0.4101)) == (
        "intervals overlapping; by the means −39.2 %; 2 of 2 seeds' models below the planner's mean beyond ±5 %")
    assert planner_reading(seeds(0.40, 0.41), seeds(0.40, 0.41)).startswith("intervals overlapping; by the means 0.0 % (less than 5 % apart)")
