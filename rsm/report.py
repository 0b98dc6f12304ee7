"""Standalone HTML reports: one file, figures embedded as base64 PNG, every string escaped.

The building blocks — :func:`table_html`, :func:`figure_html`, :func:`text_html`,
:func:`section`, :func:`page`, :func:`write_page` — are shared with other reports
(the drill-string case study); :func:`html` assembles the fit report: ANOVA, fit
statistics, coefficients, equations and the diagnostic plots.

Examples
--------
>>> import pandas as pd
>>> print(table_html(pd.DataFrame({"<b>": [1.5]})))  # doctest: +ELLIPSIS
<table class="dataframe data">...&lt;b&gt;...
>>> "<h2>a &amp; b</h2>" in section("a & b", "")
True
"""

from __future__ import annotations

import base64
import html as _html
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from rsm.fileio import figure_png, write_text_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rsm.fit.result import FitResult

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 70em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; }
table.data { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
table.data th, table.data td { padding: 0.2em 0.6em; border-bottom: 1px solid #eee;
  text-align: right; }
table.data th:first-child, table.data td:first-child { text-align: left; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
figure { display: inline-block; margin: 0.5em; } figcaption { text-align: center; }
.note { color: #a33; }
"""


def esc(text: object) -> str:
    """HTML-escape any user-supplied string (names, titles, notes)."""
    return _html.escape(str(text), quote=True)


def table_html(frame: pd.DataFrame, float_format: str = "{:.6g}", index: bool = True) -> str:
    """A DataFrame as an HTML table (cells and headers escaped, NaN/None shown empty)."""

    def fmt(v: object) -> str:
        if v is None or (isinstance(v, float) and v != v):
            return ""
        if isinstance(v, float):
            return float_format.format(v)
        return str(v)

    return frame.to_html(classes="data", border=0, escape=True, index=index,
                         formatters={c: fmt for c in frame.columns}, na_rep="")


def figure_html(fig: Figure, caption: str = "", dpi: int = 110) -> str:
    """A matplotlib figure as an embedded PNG (base64 data URI) with an escaped caption."""
    data = base64.b64encode(figure_png(fig, dpi=dpi)).decode("ascii")
    cap = f"<figcaption>{esc(caption)}</figcaption>" if caption else ""
    return f'<figure><img alt="{esc(caption)}" src="data:image/png;base64,{data}">{cap}</figure>'


def text_html(text: str) -> str:
    """Preformatted, escaped text (equations, printed tables)."""
    return f"<pre>{esc(text)}</pre>"


def section(title: str, body: str) -> str:
    """A titled section; ``body`` is HTML already built by the functions here."""
    return f"<section><h2>{esc(title)}</h2>\n{body}\n</section>"


def page(title: str, sections: Sequence[str], subtitle: str = "") -> str:
    """A complete standalone HTML document."""
    sub = f"<p>{esc(subtitle)}</p>" if subtitle else ""
    body = "\n".join(sections)
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{STYLE}</style></head>\n"
            f"<body><h1>{esc(title)}</h1>{sub}\n{body}\n</body></html>\n")


def write_page(path: str | os.PathLike, document: str, force: bool = False) -> Path:
    """Write an HTML document atomically (refuses to overwrite unless ``force``)."""
    return write_text_atomic(path, document, force=force)


def html(result: FitResult, path: str | os.PathLike, title: str | None = None, force: bool = False,
         plots: bool = True) -> Path:
    """Write the fit report of a :class:`rsm.FitResult` to ``path`` and return the path.

    Sections: model summary, ANOVA, fit statistics, coefficients (coded and actual),
    equations, the fit summary and the diagnostic, contour and surface plots (these
    need the runs, so a result loaded from a model file gets the tables only).

    Examples
    --------
    >>> import pathlib, re, tempfile, rsm
    >>> data = rsm.datasets.load("montgomery_11_2")
    >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     doc = html(res, pathlib.Path(tmp) / "yield.html", plots=False).read_text()
    >>> re.findall("<h2>(.*?)</h2>", doc)[:3]
    ['Model', 'ANOVA (Type III partial sum of squares)', 'Fit statistics']
    """
    from rsm.fit.result import format_stats

    m = result.model
    title = title or f"Response surface for {m.response}"
    stats = pd.DataFrame({"value": {k: v for k, v in result.stats.items()
                                    if k not in ("note", "pred_r2_base")}})
    parts = [
        section("Model", text_html(str(result).split("\n\n", 1)[0])),
        section("ANOVA (Type III partial sum of squares)", table_html(result.anova))
        if not result.anova.empty else "",
        section("Fit statistics", text_html(format_stats(result.stats)) + table_html(stats))
        if result.stats else "",
        section("Coefficients in terms of coded factors", table_html(result.coefficient_table()))
        if m.coefficients_coded is not None else "",
        section("Coefficients in terms of actual factors",
                table_html(result.coefficient_table(coded=False), float_format="{:.10g}")),
        section("Final equations", "".join(
            text_html(result.equation(coded=c)) for c in (True, False)
            if not c or m.coefficients_coded is not None)),
    ]
    if len(result.steps):
        parts.append(section("Selection steps", table_html(result.steps)))
    if result.aliased:
        aliased = pd.DataFrame({"aliased with": {t: ", ".join(f"{c:+.4g} {k}" for k, c in combo)
                                                 for t, combo in result.aliased.items()}})
        parts.append(section("Aliased terms (removed before fitting)", table_html(aliased)))
    if result.has_data:
        parts.append(section("Fit summary (sequential model comparison)",
                             table_html(result.fit_summary())))
        if plots:
            from rsm.plots import diagnostic_figures

            figs = diagnostic_figures(result)
            parts.append(section("Diagnostics and response surface",
                                 "\n".join(figure_html(f, name) for name, f in figs.items())))
    prov = m.provenance
    subtitle = (f"drillrsm {prov.get('version', '')}, {prov.get('created', '')}, "
                f"data sha256 {str(prov.get('data_sha256', ''))[:12]}")
    return write_page(path, page(title, parts, subtitle), force=force)
