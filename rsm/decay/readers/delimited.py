"""Generic delimited text: comma, semicolon, tab or whitespace; decimal point or comma.

Leading comment lines (``#``, ``%``, ``//``) and non-numeric preamble lines
are skipped; the last non-numeric line before the data is the header (if
there is none, columns are ``col1``, ``col2``...). Units come from ``[...]``
or ``(...)`` in header names. The time column is the one named ``time``/``t``
(or the first); the signal the first other column, unless chosen by name or
0-based index.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from rsm.decay.readers.text import build_trace, located, numeric_rows, pick_column, split_fields
from rsm.decay.trace import Trace
from rsm.units import split_header

_COMMENT = ("#", "%", "//")
_NUMBER = re.compile(r"[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?")
_DECIMAL_COMMA = re.compile(r"[+-]?\d*,\d+([eE][+-]?\d+)?")
_TIME_NAMES = ("time", "t", "flow-time", "zeit", "timestamp", "time_s")
#: header names of row-counter columns, never the signal
INDEX_NAMES = ("", "#", "index", "steps", "step", "substeps", "sample", "no.", "nr")
#: lines looked at for the header and the delimiter
SNIFF_LINES = 200


@dataclass
class Table:
    """A parsed numeric table with its header."""

    names: list[str]
    units: list[str]
    data: np.ndarray
    preamble: list[str]
    delimiter: str
    decimal: str
    lines: np.ndarray


def _split(line: str, delim: str) -> list[str]:
    return split_fields(line, None if delim == " " else delim)


def _is_numeric(tokens: list[str]) -> bool:
    return bool(tokens) and all(_NUMBER.fullmatch(tok) for tok in tokens)


def _sniff(sample: list[str]) -> tuple[str, str]:
    """(delimiter, decimal) from the first data lines."""
    for delim in ("\t", ";", ","):
        counts = {ln.count(delim) for ln in sample}
        if len(counts) == 1 and counts.pop() > 0:
            break
    else:
        delim = " "
    decimal = "."
    if delim != ",":
        toks = [tok for ln in sample for tok in _split(ln, delim)]
        if any(_DECIMAL_COMMA.fullmatch(tok) for tok in toks):
            decimal = ","
    return delim, decimal


def read_table(path: str, lines: list[str]) -> Table:
    """Header, units and the float table of a delimited text file."""
    content = [(i + 1, ln) for i, ln in enumerate(lines)
               if ln.strip() and not ln.lstrip().startswith(_COMMENT)]
    if not content:
        raise located(path, 1, None, "no data: the file is empty or only comments")
    first_data = None
    for k, (_, ln) in enumerate(content[:SNIFF_LINES]):
        toks = [t for t in re.split(r"[\t;, ]+", ln.strip()) if t]
        if _is_numeric(toks):
            first_data = k
            break
    if first_data is None:
        raise located(path, content[0][0], None, f"no numeric row in the first {SNIFF_LINES} "
                      "non-comment lines")
    sample = [ln for _, ln in content[first_data:first_data + 20]]
    delim, decimal = _sniff(sample[:-1] if len(sample) > 2 else sample)
    width = len(_split(content[first_data][1], delim))
    if first_data > 0:
        header_line, header = content[first_data - 1]
        raw = _split(header.strip("\r\n") if delim != " " else header, delim)
        if delim == "\t" and len(raw) == width + 1 and not raw[-1]:
            raw = raw[:-1]
        if len(raw) != width:
            raw = _header_by_width(header, width, delim)
        if len(raw) != width:
            raise located(path, header_line, None, f"header has {len(raw)} names but the data "
                          f"rows have {width} fields (delimiter {delim!r})")
    else:
        raw = [f"col{i + 1}" for i in range(width)]
    split = [split_header(n) for n in raw]
    names, units = [n for n, _ in split], [u for _, u in split]
    body = content[first_data:]
    data = numeric_rows(path, body, names, None if delim == " " else delim, decimal)
    preamble = [ln for _, ln in content[: max(0, first_data - 1)]]
    comments = [ln.strip() for ln in lines[: body[0][0]] if ln.lstrip().startswith(_COMMENT)]
    lineno = np.array([k for k, _ in body])[: data.shape[0]]
    return Table(names, units, data, comments + preamble, delim, decimal, lineno)


def _header_by_width(header: str, width: int, delim: str) -> list[str]:
    """Whitespace-separated headers whose names contain spaces ("Time [s] X Axis [mm]")."""
    if delim != " ":
        return _split(header, delim)
    parts = re.findall(r"[^\[\]()]+?\s*[\[(][^\])]*[\])]|\S+", header.strip())
    return [p.strip() for p in parts]


def default_time(names: list[str]) -> int:
    """Index of the column named like time, else 0."""
    for i, n in enumerate(names):
        if n.strip().lower() in _TIME_NAMES:
            return i
    return 0


def value_columns(names: list[str], ti: int) -> list[int]:
    """Columns that may hold the signal: not the time, not a row counter."""
    return [i for i, n in enumerate(names) if i != ti and n.strip().lower() not in INDEX_NAMES]


def parse(path: str, lines: list[str], time: str | int | None = None,
          signal: str | int | None = None, unit: str | None = None) -> Trace:
    """Read a generic delimited file; see the module docstring."""
    tab = read_table(path, lines)
    ti = pick_column(path, tab.names, time, "time", default_time(tab.names))
    candidates = value_columns(tab.names, ti)
    xi = pick_column(path, tab.names, signal, "signal", candidates[0] if candidates else None)
    return trace_from_table(path, tab, ti, xi, unit, "delimited", {})


def trace_from_table(path: str, tab: Table, ti: int, xi: int, unit: str | None, fmt: str,
                     meta: dict,
                     keep: np.ndarray | None = None, x: np.ndarray | None = None) -> Trace:
    """Build the SI trace from table columns ``ti`` (time) and ``xi`` (signal)."""
    keep = np.ones(tab.data.shape[0], dtype=bool) if keep is None else keep
    t = tab.data[keep, ti]
    x = tab.data[keep, xi] if x is None else x
    meta = {"channel": tab.names[xi], "channels": tab.names, "delimiter": tab.delimiter,
            "decimal": tab.decimal, "preamble": tab.preamble[:20], **meta}
    return build_trace(path, t, x, tab.units[ti], tab.units[xi], unit, fmt, meta,
                       tab.lines[keep], ti)
