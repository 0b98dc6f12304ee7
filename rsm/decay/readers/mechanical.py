"""ANSYS Mechanical tabular-data exports of a probe or result time history.

Tab-delimited (other delimiters accepted) with units in brackets, often a
leading row-counter column::

    \tTime [s]\tX Axis [mm]\tY Axis [mm]\tZ Axis [mm]\tTotal [mm]
    1\t1.e-003\t0.512\t...

The default signal is the first ``... Axis`` (a signed component) column —
``Total`` is a magnitude and never crosses zero. Units become SI (mm → m).
"""

from __future__ import annotations

import re

from rsm.decay.readers.delimited import default_time, read_table, trace_from_table, value_columns
from rsm.decay.readers.text import pick_column
from rsm.decay.trace import Trace

_TIME_HEADER = re.compile(r"(^|[\t;,])\s*Time\s*\[\s*\w+\s*\]")


def looks_like(lines: list[str]) -> bool:
    """A ``Time [unit]`` column header in the first 20 lines."""
    return any(_TIME_HEADER.search(ln) for ln in lines[:20])


def parse(path: str, lines: list[str], time: str | int | None = None,
          signal: str | int | None = None, unit: str | None = None) -> Trace:
    """Read a Mechanical export; see the module docstring."""
    tab = read_table(path, lines)
    ti = pick_column(path, tab.names, time, "time", default_time(tab.names))
    values = value_columns(tab.names, ti)
    axes = [i for i in values if "axis" in tab.names[i].lower()]
    signed = [i for i in values if tab.names[i].strip().lower() != "total"]
    default = (axes or signed or values or [None])[0]
    xi = pick_column(path, tab.names, signal, "signal", default)
    return trace_from_table(path, tab, ti, xi, unit, "mechanical", {})
