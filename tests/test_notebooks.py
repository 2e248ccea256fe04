"""Every notebook at the smoke profile (through the book build), and bad parameters."""
import json
import re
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
            n_figures = sum(1 for c in json.loads(nb.read_text())["cells"] for o in c.get("outputs", [])
                            if "image/png" in o.get("data", {}))
            assert n_figures > 0 and len(re.findall(r"<img ", text)) >= n_figures, f"{f} lost its figures"
    assert "tex-chtml" in (root / "_build" / "html" / "generated" / "01_system_model.html").read_text()


@pytest.mark.parametrize("params,needle", [({"seed": -1}, "seed"), ({"lp_instances": "many"}, "lp_instances"),
                                           ({"profile": "laptop"}, "profile")])
def test_bad_parameters_fail_at_the_parameters_cell(tmp_path, monkeypatch, params, needle):
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    with pytest.raises(pm.PapermillExecutionError, match=needle):
        pm.execute_notebook(str(ROOT / "notebooks" / "01_system_model.ipynb"), str(tmp_path / "out.ipynb"),
                            parameters={"profile": "smoke", **params}, progress_bar=False, cwd=str(ROOT))
