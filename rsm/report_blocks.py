"""Building blocks of the standalone HTML reports: one file, figures embedded as base64 PNG,
every string escaped.

:func:`table_html`, :func:`display_table`, :func:`figure_html`, :func:`text_html`,
:func:`facts_html`, :func:`section`, :func:`page`, :func:`write_page` and
:class:`FigureWriter` serve the fit report (:mod:`rsm.report`) and the drill-string reports
(case study, sweeps). Pages read well from a phone to a wide screen: wide tables scroll
inside their box, figures shrink to the column width, and every figure is also written as a
PNG at print resolution (:data:`rsm.fileio.PRINT_DPI`) into a folder beside the page.

Examples
--------
>>> import pandas as pd
>>> print(table_html(pd.DataFrame({"<b>": [1.5]})))  # doctest: +ELLIPSIS
<div class="scroll"><table class="dataframe data">...&lt;b&gt;...
>>> "<h2>a &amp; b</h2>" in section("a & b", "")
True
"""

from __future__ import annotations

import base64
import html as _html
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from rsm.errors import RsmError
from rsm.fileio import PRINT_DPI, figure_png, write_bytes_atomic, write_text_atomic
from rsm.tablecells import cell_text

if TYPE_CHECKING:
    from matplotlib.figure import Figure


STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 72em; color: #222;
  padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
h3 { font-size: 1.05em; }
nav.toc { font-size: 0.9em; columns: 14em; background: #f6f6f6; padding: 0.5em 1em; }
nav.toc a { display: block; }
.scroll { overflow-x: auto; max-width: 100%; }
table.data { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
table.data th, table.data td { padding: 0.2em 0.5em; border-bottom: 1px solid #eee;
  text-align: right; }
table.data td { white-space: nowrap; }
table.data td.long { white-space: normal; min-width: 16em; text-align: left; }
table.data td.text { white-space: normal; overflow-wrap: break-word; text-align: left; }
table.data td.word, table.data th.word { text-align: left; }
table.data th { vertical-align: bottom; }
@media (max-width: 1000px) {
  table.data { font-size: 0.78em; }
  table.data th, table.data td { padding: 0.15em 0.3em; }
}
table.data th:first-child, table.data td:first-child { text-align: left; }
dl.facts { display: grid; grid-template-columns: repeat(auto-fill, minmax(13em, 1fr));
  gap: 0.3em 1.2em; margin: 0.5em 0 1em; }
dl.facts div { border-left: 3px solid #4a7ab5; padding-left: 0.5em; }
dl.facts dt { font-size: 0.8em; color: #555; } dl.facts dd { margin: 0; font-weight: 600; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
.figures { display: flex; flex-wrap: wrap; gap: 0.8em; align-items: flex-start; }
figure { margin: 0.5em 0; max-width: 100%; }
figure img { max-width: 100%; height: auto; display: block; }
figcaption { text-align: center; font-size: 0.85em; color: #444; }
.note { color: #a33; }
"""
#: Table cells with at least this many characters wrap (see :func:`table_html`).
LONG_CELL = 32
#: Text cells (not numbers) with at least this many characters may wrap on narrow pages.
TEXT_CELL = 12
#: What a number cell looks like (``-1.5e-06``, ``< 0.0001``, ``12,345``).
NUMBER = re.compile(r"[<>]?\s*[-+−]?[\d.,]+(?:[eE][-+]?\d+)?\s*%?")
#: CSS pixels per inch: a figure is shown at the size it was drawn (and shrinks to fit).
CSS_PX_PER_INCH = 96


def esc(text: object) -> str:
    """HTML-escape any user-supplied string (names, titles, notes)."""
    return _html.escape(str(text), quote=True)


def table_html(frame: pd.DataFrame, float_format: str = "{:.6g}", index: bool = True) -> str:
    """A DataFrame as an HTML table in a box that scrolls sideways when the page is narrow.

    Cells and headers are escaped; NaN and None are shown empty.
    """

    def fmt(v: object) -> str:
        return cell_text(v, number=float_format.format)

    if index and isinstance(frame.columns, pd.MultiIndex):
        # the column levels' names head the index column (pandas writes an empty index
        # column even with index=False for such columns); the index's own name would add a row
        frame = frame.rename_axis(None)
    elif index and frame.index.name:  # one header row: the index name heads its column
        frame, index = frame.reset_index(), False
    table = frame.to_html(classes="data", border=0, escape=True, index=index,
                          formatters={c: fmt for c in frame.columns}, na_rep="")
    # numbers stay on one line; long text (reasons, errors) wraps instead of widening the table,
    # and shorter words (flags, names) may wrap where the page is narrow
    table = re.sub(rf"<td>([^<]{{{LONG_CELL},}})</td>", r'<td class="long">\1</td>', table)
    table = re.sub(rf"<td>([^<]{{{TEXT_CELL},}})</td>",
                   lambda m: m.group(0) if NUMBER.fullmatch(m.group(1).strip())
                   else f'<td class="text">{_breaks(m.group(1))}</td>', table)
    # shorter words align left as the longer ones in their column do ("ok", "wob_std [N]")
    table = re.sub(r"<td>([^<]+)</td>", lambda m: m.group(0) if _numeric(m.group(1))
                   else f'<td class="word">{m.group(1)}</td>', table)
    if not isinstance(frame.columns, pd.MultiIndex):  # a column of words is headed on the left
        words = [i + int(index) for i, c in enumerate(frame.columns)
                 if _word_column([fmt(v) for v in frame.iloc[:, i]])]
        head, body = table.split("</thead>", 1)
        cells = iter(range(10**9))
        head = re.sub(r"<th>", lambda m: '<th class="word">' if next(cells) in words
                      else m.group(0), head)
        table = head + "</thead>" + body
    # snake_case headers (model_minus_eq6_pp) break after their underscores, not mid-word
    table = re.sub(r"<th( class=\"word\")?>([^<]*)</th>",
                   lambda m: f"<th{m.group(1) or ''}>{_breaks(m.group(2))}</th>", table)
    return f'<div class="scroll">{table}</div>'


def _word_column(cells: Sequence[str]) -> bool:
    filled = [c for c in cells if c.strip()]
    return bool(filled) and not any(_numeric(_html.escape(c)) for c in filled)


def _numeric(cell: str) -> bool:
    """Whether an (escaped) cell reads as a number or holds no letter at all (``—``).

    >>> _numeric("&lt; 0.0001"), _numeric("1e-05"), _numeric("—"), _numeric("ok")
    (True, True, True, False)
    """
    text = _html.unescape(cell).strip()
    return bool(NUMBER.fullmatch(text)) or not re.search(r"[^\W\d_]", text)


def _breaks(text: str) -> str:
    """``text`` (escaped HTML) with line-break opportunities after ``_`` and ``;`` (not
    inside a character reference such as ``&lt;``).

    >>> _breaks("model_minus_eq6"), _breaks("off;on"), _breaks("&lt;b&gt;")
    ('model_<wbr>minus_<wbr>eq6', 'off;<wbr>on', '&lt;b&gt;')
    """
    return re.sub(r"(&#?\w+;)|([_;])(?=.)", lambda m: m.group(1) or f"{m.group(2)}<wbr>", text)


def display_table(frame: pd.DataFrame, headers: Mapping[str, str],
                  p_columns: Sequence[str] = ("p",), digits: int | None = None) -> pd.DataFrame:
    """The columns named in ``headers`` (in that order, renamed) as printed strings.

    p-value columns print as Design-Expert does (``< 0.0001``), numbers with 6
    significant digits (or ``digits``), missing values empty.

    >>> t = pd.DataFrame({"coef": [0.93254], "p": [3e-7], "note": [None]}, index=["Time"])
    >>> display_table(t, {"coef": "Coefficient", "p": "p-value", "note": ""}).iloc[0].tolist()
    ['0.93254', '< 0.0001', '']
    """
    from rsm.fit.result import format_number, format_p

    def cell(column: str, v: object) -> str:
        if column in p_columns:
            return format_p(v)
        if digits is not None:
            return cell_text(v, number=lambda x: f"{x:.{digits}g}")
        return format_number(v)

    return pd.DataFrame({label: [cell(c, v) for v in frame[c]] for c, label in headers.items()
                         if c in frame.columns}, index=frame.index)


def figure_html(fig: Figure, caption: str = "", dpi: int = PRINT_DPI,
                png: bytes | None = None) -> str:
    """A matplotlib figure as an embedded PNG (base64 data URI) with an escaped caption.

    The image is shown at the figure's drawn size (``figsize`` inches at 96 CSS px
    per inch) and shrinks to the column on narrow pages; ``png`` reuses bytes
    already rendered.
    """
    data = base64.b64encode(png if png is not None else figure_png(fig, dpi=dpi)).decode("ascii")
    width = round(fig.get_figwidth() * CSS_PX_PER_INCH)
    cap = f"<figcaption>{esc(caption)}</figcaption>" if caption else ""
    return (f'<figure style="width: {width}px"><img alt="{esc(caption)}" width="{width}" '
            f'src="data:image/png;base64,{data}">{cap}</figure>')


def figures_html(items: Sequence[str]) -> str:
    """Figures (from :func:`figure_html`) side by side, wrapping to the page width."""
    return f'<div class="figures">{"".join(items)}</div>' if items else ""


def slug(text: str) -> str:
    """A file- and anchor-safe name: ``"Cook's distance"`` → ``cook-s-distance``.

    >>> slug("Contour: Time × Temp"), slug("amplitude_m_vs_rpm")
    ('contour-time-temp', 'amplitude_m_vs_rpm')
    """
    return re.sub(r"[^a-z0-9_]+", "-", text.lower()).strip("-") or "figure"


class FigureWriter:
    """Writes each figure as ``<folder>/<slug>.png`` at print resolution and embeds it.

    Nothing is replaced without ``force``; :meth:`check` raises before any work
    when the folder already holds PNGs. With ``progress`` a line on standard error counts
    the figures rendered (a report of 40 figures takes seconds); :meth:`close` ends it.
    """

    def __init__(self, folder: str | os.PathLike | None, force: bool = False,
                 progress: bool = False):
        self.folder = None if folder is None else Path(folder)
        self.force = force
        self.written: list[Path] = []
        self.progress = progress
        self._bar = None

    def close(self) -> None:
        """End the progress line (when ``progress`` drew one)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def check(self) -> None:
        """Refuse up front (before any rendering) to overwrite PNGs unless ``force``."""
        if self.folder is not None and not self.force and self.folder.is_dir() and any(
                self.folder.glob("*.png")):
            raise RsmError(f"{self.folder} already holds figures; pass force=True (CLI: "
                           "--force) to overwrite them or choose another report path")

    def html(self, fig: Figure, caption: str, name: str | None = None) -> str:
        """Render ``fig`` once: PNG file (when a folder is set) and embedded image."""
        if self.progress and self._bar is None:
            import sys

            from tqdm import tqdm

            self._bar = tqdm(desc="report", unit="figure", file=sys.stderr)
        png = figure_png(fig, dpi=PRINT_DPI)
        if self._bar is not None:
            self._bar.update()
        if self.folder is not None:
            path = self.folder / f"{slug(name or caption)}.png"
            if path in self.written:
                raise RsmError(f"two figures of one report would both be written to {path}")
            self.written.append(write_bytes_atomic(path, png, force=self.force))
            caption = f"{caption} ({self.folder.name}/{path.name})"
        return figure_html(fig, caption, png=png)


def text_html(text: str) -> str:
    """Preformatted, escaped text (equations, printed tables)."""
    return f"<pre>{esc(text)}</pre>"


def paragraphs_html(texts: Sequence[str]) -> str:
    """Escaped paragraphs."""
    return "".join(f"<p>{esc(t)}</p>" for t in texts)


def facts_html(facts: Mapping[str, str]) -> str:
    """Key figures as a wrapping grid of labelled values (the overview's statistics).

    >>> facts_html({"R²": "0.98"})
    '<dl class="facts"><div><dt>R²</dt><dd>0.98</dd></div></dl>'
    """
    items = "".join(f"<div><dt>{esc(k)}</dt><dd>{esc(v)}</dd></div>" for k, v in facts.items())
    return f'<dl class="facts">{items}</dl>'


def section(title: str, body: str) -> str:
    """A titled section (anchor ``#<slug>`` for the contents); ``body`` is HTML built here."""
    return f'<section id="{slug(title)}"><h2>{esc(title)}</h2>\n{body}\n</section>'


def page(title: str, sections: Sequence[str], subtitle: str = "", contents: bool = True) -> str:
    """A complete standalone HTML document; with ``contents``, a linked list of the sections."""
    sections = [s for s in sections if s]
    sub = f"<p>{esc(subtitle)}</p>" if subtitle else ""
    toc = ""
    if contents and len(sections) > 3:
        links = re.findall(r'<section id="([^"]*)"><h2>(.*?)</h2>', "\n".join(sections))
        toc = '<nav class="toc">' + "".join(f'<a href="#{i}">{t}</a>' for i, t in links) + "</nav>"
    body = "\n".join(sections)
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>{esc(title)}</title><style>{STYLE}</style></head>\n"
            f"<body><h1>{esc(title)}</h1>{sub}{toc}\n{body}\n</body></html>\n")


def write_page(path: str | os.PathLike, document: str, force: bool = False) -> Path:
    """Write an HTML document atomically (refuses to overwrite unless ``force``)."""
    return write_text_atomic(path, document, force=force)


def figures_folder(path: str | os.PathLike) -> Path:
    """Where a report's PNGs go: ``<stem>_figures/`` beside the page.

    >>> figures_folder("out/zeta.html").as_posix()
    'out/zeta_figures'
    """
    p = Path(path)
    return p.with_name(f"{p.stem}_figures")
