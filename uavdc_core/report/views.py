"""The records a page shows: each table, figure and sentence of a page is one call into the package
that returns one of these, and the page's cell ends with its ``show()``.

A record holds what it shows and nothing the page still has to compute: :class:`Table` the rows of
:func:`~uavdc_core.report.plotting.table`, :class:`Figure` a drawn matplotlib figure with its name
and caption (:func:`~uavdc_core.report.pages.figure`), :class:`Text` a paragraph of Markdown and
:class:`Printed` a line for the cell's output stream.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Table", "Figure", "Text", "Printed", "Shown"]


@dataclass(frozen=True)
class Table:
    """A numbered table (label ``tbl-<name>``) from ``{row name: {column: value}}``."""
    rows: dict[str, dict[str, Any]]
    caption: str
    name: str
    index: str = ""
    fmt: str | dict[str, str] = "{:.3f}"
    columns: list[str] | None = None

    def show(self):
        from .plotting import table
        return table(self.rows, self.columns, self.fmt, self.index, self.caption, self.name)


@dataclass(frozen=True)
class Figure:
    """A drawn figure, glued under ``name`` with its caption (label ``fig-<name>``).

    Every figure of the book passes here, so here its error bars are kept from setting its scale:
    each panel is scaled to what it shows, an error bar far above is cut and marked
    (:func:`~.panel_scale.cap_error_bars`), and the caption gains the sentence that names each cut
    bar and where its interval ends."""
    fig: Any
    name: str
    caption: str

    def __post_init__(self):
        from .panel_scale import cap_error_bars, cut_words
        cuts = cap_error_bars(self.fig)
        if cuts:  # the caption is a field of a frozen record: set once, here, before anyone reads it
            object.__setattr__(self, "caption", self.caption.rstrip() + cut_words(cuts))

    def show(self):
        from .pages import figure
        return figure(self.fig, self.name, self.caption)


@dataclass(frozen=True)
class Text:
    """A paragraph of Markdown."""
    markdown: str

    def show(self):
        from IPython.display import Markdown
        return Markdown(self.markdown)


@dataclass(frozen=True)
class Printed:
    """A line printed to the cell's output (a note where a table has nothing to show)."""
    line: str

    def show(self) -> None:
        print(self.line)


@dataclass(frozen=True)
class Shown:
    """Several records shown one after another in one cell (the last one as the cell's value)."""
    parts: tuple = field(default_factory=tuple)

    def show(self):
        from IPython.display import display
        for part in self.parts[:-1]:
            out = part.show()
            if out is not None:
                display(out)
        return self.parts[-1].show() if self.parts else None
