"""Every notebook at the smoke profile (through the book build), and bad parameters."""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import papermill as pm
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def results(smoke_book, page):
    return json.loads((smoke_book[1] / f"{page}.json").read_text())


def test_system_model_page(smoke_book):
    r = results(smoke_book, "01_system_model")
    assert r["profile"] == "smoke"
    assert r["hover_power_w"] == pytest.approx(168.49)
    assert r["lp_hungarian_max_gap"] < 1e-9
    ref = r["reference"]
    assert ref["random"]["mean"] < ref["planner"]["mean"] < r["upper_bound"]
    assert set(r["allocator_check"]) >= {"100x10"}
    # one function for every page's reference numbers: page 01's random policy and planner are page 03's
    r03 = results(smoke_book, "03_offline_comparison")["reference"]
    for name in ("random", "planner"):
        assert ref[name]["mean"] == pytest.approx(r03[name]["mean"], rel=1e-12), name


def test_smoke_results_equal_the_golden_copy(smoke_book):
    """Every number of the smoke book is what the committed copy of this CPU family holds (timings
    and the commit aside): a refactor that moves code changes none of them. The copies of the other
    families hold the same numbers within golden.REL_TOL. A change meant to alter results refreshes
    this family's copy (``python -m tests.golden results/smoke``) and says so."""
    import golden
    from uavdc_core import provenance

    built = smoke_book[1]
    copies = golden.copies()
    assert copies, "tests/golden/smoke holds no copy: python -m tests.golden <results folder of a smoke build>"
    assert golden.family_of(built) == provenance.cpu_family()
    for family, folder in copies.items():
        own = family == provenance.cpu_family()
        drop = () if own else golden.FAMILY_KEYS
        rel = 0.0 if own else golden.REL_TOL
        expected = sorted(p.name for p in folder.glob("*.json"))
        assert expected == sorted(p.name for p in built.glob("*.json")), family
        changed = {name: golden.differences(golden.strip(json.loads((folder / name).read_text()), drop),
                                            golden.strip(json.loads((built / name).read_text()), drop), rel=rel)
                   for name in expected}
        changed = {k: v[:5] for k, v in changed.items() if v}
        how = "bit for bit" if own else f"within {rel:g} (another CPU family)"
        assert not changed, (f"results differ from tests/golden/smoke/{folder.name} {how} "
                             f"(refresh this family's copy if that is intended): {changed}")
    own = copies.get(provenance.cpu_family())
    if own is not None:
        one = json.loads((own / "03_offline_comparison.json").read_text())
        one["methods"]["bc"]["mean"] += 1e-12                     # the exact comparison sees the last bit
        assert golden.differences(one, golden.strip(results(smoke_book, "03_offline_comparison")))
    one = golden.strip(results(smoke_book, "03_offline_comparison"))
    moved = json.loads(json.dumps(one))
    bc = moved["methods"]["bc"]["mean"]                           # ... and the tolerant one a real change
    moved["methods"]["bc"]["mean"] = bc + max(10 * golden.REL_TOL * abs(bc), 2 * golden.ABS_FLOOR)
    assert golden.differences(one, moved, rel=golden.REL_TOL)
    assert not golden.differences(one, json.loads(json.dumps(one)), rel=golden.REL_TOL)


def test_the_golden_copy_is_written_for_the_family_that_made_the_results(tmp_path, monkeypatch):
    import golden

    results = tmp_path / "results"
    results.mkdir()
    for page, family in (("a", "AVX2"), ("b", "AVX2")):
        (results / f"{page}.json").write_text(json.dumps({"cpu_family": family, "x": 1.0, "wall_s": 3.0}))
    monkeypatch.setattr(golden, "HERE", tmp_path / "golden")
    out = golden.write(results)
    assert out.name == "avx2" and set(golden.copies()) == {"AVX2"}
    assert json.loads((out / "a.json").read_text()) == {"cpu_family": "AVX2", "x": 1.0}   # timings dropped
    (results / "b.json").write_text(json.dumps({"cpu_family": "AVX512+AMX", "x": 1.0}))
    with pytest.raises(ValueError, match="2 CPU families"):
        golden.write(results)


def test_the_toc_is_written_from_pages_yml(tmp_path):
    """book/pages.yml is the one list of pages: the committed _toc.yml is what the build writes
    from it, and every executed page has its notebook."""
    from uavdc_core.report import book

    pages = book.load_pages(ROOT / "book" / "pages.yml")
    assert (ROOT / "_toc.yml").read_text() == book.toc_text(pages), \
        "_toc.yml differs from book/pages.yml: run scripts/build_book.py (or uavdc_core.report.book.write_toc)"
    assert all((ROOT / p["notebook"]).is_file() for p in pages if "notebook" in p)
    moved = pages[1:] + pages[:1]                  # a reordered list gives another toc
    assert book.toc_text(moved) != book.toc_text(pages)
    bad = tmp_path / "pages.yml"
    bad.write_text(yaml.safe_dump([{k: v for k, v in p.items() if k != "part"} for p in pages]))
    with pytest.raises(ValueError, match="needs 'part'"):
        book.load_pages(bad)



def test_every_page_names_every_built_in_profile_it_takes():
    """The reproducibility page lists each notebook's parameters from its parameters cell: a profile
    parameter whose comment leaves a built-in profile out (it once read "smoke, cpu, paper") fails."""
    from uavdc_core.profiles import PROFILE_NAMES
    from uavdc_core.report.reproducibility import notebook_parameters

    checked = 0
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for name, _, what in notebook_parameters(nb):
            if name == "profile":
                checked += 1
                missing = [p for p in PROFILE_NAMES if not re.search(rf"\b{p}\b", what)]
                assert not missing, f"{nb.name}: its profile parameter's comment omits {missing}: {what!r}"
    assert checked >= 8
    assert set(PROFILE_NAMES) >= {"smoke", "cpu", "full", "paper"}

def test_every_toc_page_has_html_with_its_figures(smoke_book):
    root = smoke_book[0]
    toc = yaml.safe_load((root / "_toc.yml").read_text())
    files = [toc["root"]] + [c["file"] for part in toc["parts"] for c in part["chapters"]]
    for f in files:
        html = root / "_build" / "html" / f"{f}.html"
        assert html.is_file(), f"{f} produced no HTML"
        text = html.read_text()
        nb = root / f"{f}.ipynb"
        if nb.is_file():
            cells = json.loads(nb.read_text())["cells"]
            outputs = [o for c in cells for o in c.get("outputs", [])]
            # Every figure is glued (myst-nb's glue: papermill.record outputs) as SVG, sharp at any zoom,
            # and shown once, numbered, with its caption, where the page's {glue:figure} puts it.
            n_figures = sum(1 for o in outputs if "application/papermill.record/image/svg+xml" in o.get("data", {}))
            assert n_figures > 0, f"{f} drew no figure"
            assert not any(k.endswith("image/png") for o in outputs for k in o.get("data", {})), f"{f}: a PNG figure"
            assert len(re.findall(r"<img ", text)) >= n_figures, f"{f} lost its figures"
            assert text.count("<figcaption") >= n_figures, f"{f}: a figure without a caption"
            # Parameter cells (the page's own and papermill's) are not shown; code is one click away.
            assert all("remove-cell" in c["metadata"].get("tags", []) for c in cells
                       if {"parameters", "injected-parameters"} & set(c["metadata"].get("tags", []))), f
            assert "remove-stderr" not in json.dumps([c["metadata"] for c in cells]), f"{f} hides its stderr"
    assert "tex-chtml" in (root / "_build" / "html" / "generated" / "01_system_model.html").read_text()


def test_the_main_comparison_is_rendered_while_the_studies_train(smoke_book):
    """make book renders pages 01-03 as soon as the main comparison's jobs are done (the fixture asks
    for it whatever the studies cost), the studies training beside them from then on, and renders the
    whole book once they are trained; each page is executed once."""
    from uavdc_core.report import book

    out = (smoke_book[0] / "build.out").read_text()
    ready = out.index("[book] the main comparison's pages (01_system_model, 02_behaviour_policies, "
                      "03_offline_comparison) are ready at")
    studies = out.index("[book] training every job of the book")
    assert out.index("[book] training the main comparison's jobs first") < studies < ready
    assert ready < out.index("[book] 04_system_settings_n_devices:")
    assert out.count("[book] 03_offline_comparison: notebooks/") == 1
    log = json.loads((smoke_book[0] / "generated" / "build_log.json").read_text())
    assert [r["page"] for r in log["pages"]] == book.executed_pages(book.load_pages(smoke_book[0] / "book" / "pages.yml"))


@pytest.mark.parametrize("params,needle", [({"seed": -1}, "seed"), ({"lp_instances": "many"}, "lp_instances"),
                                           ({"profile": "laptop"}, "profile")])
def test_bad_parameters_fail_at_the_parameters_cell(tmp_path, monkeypatch, params, needle):
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    with pytest.raises(pm.PapermillExecutionError, match=needle):
        pm.execute_notebook(str(ROOT / "notebooks" / "01_system_model.ipynb"), str(tmp_path / "out.ipynb"),
                            parameters={"profile": "smoke", **params}, progress_bar=False, cwd=str(ROOT))


def test_behaviour_page(smoke_book):
    r = results(smoke_book, "02_behaviour_policies")
    assert set(r["methods"]) == {"sac", "td3", "bc", "td3_bc", "sac_n"}
    for m, s in r["methods"].items():
        assert s["n"] == 2 and len(s["values"]) == 2, m
    assert set(r["datasets"]) == {"SAC", "TD3"} and all(d["episodes"] > 0 for d in r["datasets"].values())
    assert all(len(c) == 2 and c[0]["steps"] for c in r["curves"].values())


def test_offline_comparison_has_all_eight_methods(smoke_book):
    from uavdc_core.pipeline.experiments import METHODS
    r = results(smoke_book, "03_offline_comparison")
    assert list(r["methods"]) == list(METHODS)
    assert r["paper"] == {"llm_crdt": 2.2975}
    assert r["backbone"]["name"] == "smollm2" and r["backbone"]["pretrained"]
    dt = r["methods"]
    assert dt["llm_crdt"]["n_trainable"] < dt["llm_crdt"]["n_total"]   # LoRA: the backbone is frozen
    assert dt["dt"]["n_trainable"] == dt["dt"]["n_total"]               # DT: everything trains
    assert r["upper_bound"] > r["reference"]["planner"]["mean"]
    greedy = r["critic_greedy"]  # issue 33's probe: every training seed's critics, both bases, every spread
    assert set(greedy["per_seed"]) == {"0", "1"} and greedy["spreads"][0] == "0.0" and "uniform" in greedy["spreads"]
    for per_base in greedy["per_seed"].values():
        assert set(per_base) == {"behaviour", "dt"} and all(set(v) == set(greedy["spreads"]) for v in per_base.values())
    assert all(len(greedy["minus_base"][b]) == len(greedy["spreads"]) - 1 for b in ("behaviour", "dt"))


@pytest.mark.parametrize("sweep", ["n_devices", "d_max", "omega_max", "height"])
def test_every_sweep_value_is_present(smoke_book, sweep):
    from uavdc_core import load_profile
    from uavdc_core.pipeline import studies
    r = results(smoke_book, f"04_system_settings_{sweep}")
    values = [str(v) for v in getattr(studies.study_config(load_profile("smoke")), sweep)]
    assert len(r["methods"]) == 8
    for m, per_value in r["methods"].items():
        assert list(per_value) == values, (m, list(per_value))
    assert list(r["reference"]) == values


def test_dataset_quality_and_quantity(smoke_book):
    r = results(smoke_book, "05_dataset_quality")
    assert set(r["quality"]) == {"sac", "td3"}
    assert set(r["quantity"]) == {"0.2", "1.0"}
    assert all(set(v) == {"dt", "llm_dt", "llm_crdt"} for v in r["quality"].values())


def test_scheduler_page(smoke_book):
    import math
    r = results(smoke_book, "06_scheduler_comparison")
    assert r["values"] and list(r["results"]) == [str(v) for v in r["values"]]
    for per_value in r["results"].values():
        assert set(per_value) == {"optimal", "random", "data_aware", "gain_aware"}
        for entry in per_value.values():
            assert entry["llm_crdt"]["n"] == 2 and entry["planner"]["n"] == 2  # 2 seeds; 2 episodes
    # (over a whole episode a baseline may beat Algorithm 1: it is optimal per slot, not per episode)
    gains = [g for d in r["gain_pct"].values() for g in d.values()]
    assert math.isclose(r["max_gain_pct"], max(gains))
    # At Table I's system the page flies the main comparison's models: page 03's seeds, page 03's
    # LLM-CRDT under Algorithm 1, the reference's planner.
    r03 = results(smoke_book, "03_offline_comparison")
    t1 = r["table_i"]
    assert set(t1) == {"optimal", "random", "data_aware", "gain_aware"}
    assert t1["optimal"]["llm_crdt"]["values"] == r03["methods"]["llm_crdt"]["values"]
    assert math.isclose(t1["optimal"]["planner"]["mean"], r03["reference"]["planner"]["mean"])
    assert 0 <= r["rb_contention"]["share_contended"] <= 1


def test_lora_page_parameter_counts(smoke_book):
    r = results(smoke_book, "07_lora_rank")
    assert r["gpt2_increments_match_paper"] is True
    base = r["gpt2_counts"]["0"]["total"]
    assert [r["gpt2_counts"][k]["total"] - base for k in ("8", "16", "24", "32")] == [442_368, 884_736, 1_327_104, 1_769_472]
    full = r["trained_counts"]["full"]
    assert full["trainable"] == full["used"] == full["total"] - full["token_embeddings"] > 0
    assert r["trained_counts"]["0"]["lora"] == 0


def test_context_page(smoke_book):
    r = results(smoke_book, "08_context_and_backbone")
    assert set(r["efficiency"]) == {f"smollm2:{n}|{k}" for n in (1, 2) for k in (3, 5)}
    assert r["backbones"]["gpt2"]["#layers"] == 12 and r["backbones"]["gpt2-xl"]["hidden size"] == 1600


def test_claims_page_has_a_verdict_in_every_row(smoke_book):
    from uavdc_core.report.claims import VERDICTS
    r = results(smoke_book, "09_claims")
    assert len(r["rows"]) >= 12
    assert all(row["verdict"] in VERDICTS for row in r["rows"])
    # Every results file is there, so a claim is untested only because a model it compares is not
    # shown to be at its plateau, and its note says so.
    untested = [row for row in r["rows"] if row["verdict"] == "not tested at this profile"]
    assert all("plateau" in row["note"] for row in untested), untested
    assert len(untested) < len(r["rows"])


@pytest.mark.parametrize("notebook,params,needle", [
    ("04_system_settings.ipynb", {"sweep": "speed"}, "sweep"),
    ("05_dataset_quality.ipynb", {"fractions": [-0.1, 1.0]}, "fractions"),
    ("07_lora_rank.ipynb", {"ranks": [0, 100_000]}, "ranks"),
    ("08_context_and_backbone.ipynb", {"layers": [99]}, "layers"),
    ("02_behaviour_policies.ipynb", {"profile": "laptop"}, "profile"),
])
def test_bad_parameters_of_later_pages(tmp_path, monkeypatch, notebook, params, needle):
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))  # the default cache keeps SmolLM2's conversion
    with pytest.raises(pm.PapermillExecutionError, match=needle):
        pm.execute_notebook(str(ROOT / "notebooks" / notebook), str(tmp_path / "out.ipynb"),
                            parameters={"profile": "smoke", **params}, progress_bar=False, cwd=str(ROOT))


def test_a_parameter_the_page_does_not_have_is_an_error(tmp_path, monkeypatch):
    """papermill only warns about an unknown parameter; the page must stop."""
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    with pytest.raises(pm.PapermillExecutionError, match=r"unknown parameter.*seeds"):
        pm.execute_notebook(str(ROOT / "notebooks" / "09_claims.ipynb"), str(tmp_path / "out.ipynb"),
                            parameters={"profile": "smoke", "seeds": [1]}, progress_bar=False, cwd=str(ROOT))


def test_the_claims_page_reads_the_results_of_a_profile_yaml(tmp_path, monkeypatch):
    """Pages 01-08 at a profile YAML write to results/<name>-<hash>/ (its content is no built-in
    profile's); the claims page given the same path reads that folder, not results/<name>/, and
    writes its own results beside them."""
    from uavdc_core import load_profile
    from uavdc_core.report.results import save_results
    from uavdc_core.report.verdicts import HELD
    from claim_records import main_page, seeds

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path / "results"))
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "cache"))
    path = tmp_path / "mine.yaml"
    shutil.copy(ROOT / "uavdc_core" / "profiles" / "smoke.yaml", path)
    prof = load_profile(str(path))
    folder = save_results("03_offline_comparison", prof, main_page(llm_crdt=seeds(2.0, 2.1))).parent
    assert folder.name.startswith("mine-")
    pm.execute_notebook(str(ROOT / "notebooks" / "09_claims.ipynb"), str(tmp_path / "out.ipynb"),
                        parameters={"profile": str(path)}, progress_bar=False, cwd=str(ROOT))
    rows = {r["claim"]: r for r in json.loads((folder / "09_claims.json").read_text())["rows"]}
    assert rows["LLM-CRDT beats every benchmark"]["verdict"] == HELD, rows["LLM-CRDT beats every benchmark"]


def _without_timings(obj):
    """A results file less what two builds of the same numbers differ in: timings, the commit and
    the plan's core-hours, which come from the cache's measured speed (golden.strip)."""
    import golden
    return golden.strip(obj)


def test_same_commit_same_numbers_with_one_worker_or_two(smoke_book, tmp_path):
    """Issue 13: the smoke book (every job trained up front by two pool workers) and pages 01-03
    rebuilt from an empty cache with one worker (each job computed lazily in the page's kernel,
    which has two threads) give the same results files, timings aside."""
    from conftest import BOOK_SOURCES
    first, results = smoke_book
    root = tmp_path / "book"
    root.mkdir()
    for name in BOOK_SOURCES:
        (shutil.copytree if (first / name).is_dir() else shutil.copy)(first / name, root / name)
    env = dict(os.environ, UAVDC_CACHE=str(tmp_path / "cache"), UAVDC_RESULTS=str(tmp_path / "results"),
               UAVDC_WORKERS="1")
    pages = ["01_system_model", "02_behaviour_policies", "03_offline_comparison"]
    proc = subprocess.run([sys.executable, str(root / "scripts" / "build_book.py"), "--profile", "smoke",
                           "--no-html", "--only", *pages], cwd=root, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    for page in pages:
        a = json.loads((results / f"{page}.json").read_text())
        b = json.loads((tmp_path / "results" / "smoke" / f"{page}.json").read_text())
        assert _without_timings(a) == _without_timings(b), page


def test_the_book_names_one_commit_cpu_family_and_precision(smoke_book):
    """The landing page's verdicts, the reproducibility page and every results file take the
    commit, the CPU family and the precision from one place (uavdc_core.provenance)."""
    from uavdc_core import provenance

    root, res = smoke_book
    files = [json.loads(p.read_text()) for p in sorted(res.glob("*.json"))]
    assert {r["commit"] for r in files} == {provenance.commit()}
    assert {r["cpu_family"] for r in files} == {provenance.cpu_family()}
    assert {r["dt_precision"] for r in files} == {provenance.resolve_precision("fp32")}   # smoke's dt.precision
    short = provenance.commit(short=True)
    repro = (root / "generated" / "reproducibility.md").read_text()
    verdicts = (root / "generated" / "verdicts.md").read_text()
    for page in (repro, verdicts):
        assert f"`{short}`" in page and provenance.cpu_family() in page, page[:400]
    assert "commit `unknown`" not in repro
