"""A page's table, figure or sentence reaches the reader only if IPython displays it.

IPython shows the value of a cell's last top-level expression, never one inside an ``if``, ``for`` or
``with`` block, nor one followed by another statement. A ``.show()`` there is computed and dropped
without a trace; at the smoke profile the branch may never run, so only a cpu build would lose it
(page 03's critic-trust sentence was lost that way).
"""
from __future__ import annotations

import ast
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def dropped_shows(source: str) -> list[str]:
    """The ``X.show()`` expression statements of a cell whose value IPython would not display."""
    tree = ast.parse(source)
    shown = tree.body[-1] if tree.body else None
    out = []
    for node in ast.walk(tree):
        if (isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)
                and ast.unparse(node.value.func).endswith(".show") and node is not shown):
            out.append(ast.unparse(node))
    return out


def test_the_check_finds_a_show_that_ipython_drops():
    assert dropped_shows("if x:\n    words.show()\n") == ["words.show()"]
    assert dropped_shows("a.show()\nb = 1\n") == ["a.show()"]
    assert dropped_shows("display(a.show())\nif x:\n    display(b.show())\nc.show()\n") == []


def test_no_page_computes_a_table_or_text_it_never_displays():
    problems = []
    for nb_path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb_path.read_text())["cells"]
        for i, cell in enumerate(cells):
            if cell["cell_type"] == "code":
                problems += [f"{nb_path.name} cell {i}: {s} (wrap it in display())"
                             for s in dropped_shows("".join(cell["source"]))]
    assert not problems, "\n".join(problems)
