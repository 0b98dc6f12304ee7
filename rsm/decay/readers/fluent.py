"""ANSYS Fluent report files (``*-rfile.out``).

Layout (decay-analysis notes §2.1)::

    "report-def-0-rfile"                          ← quoted report-file name
    "Time Step" "report-def-0 etc.."              ← abbreviated: not parsed
    ("Time Step" "report-def-0" "flow-time")      ← Scheme tuple: names and order
    1 0.0012 0.001
    2 0.0011 0.002

Steady runs index by ``"Iteration"`` without ``flow-time`` and are refused.
Fluent appends on continuation, so step indices repeat: the last row of each
step is kept. A crash leaves a truncated last row: dropped with a warning.
Report files carry no units (pass ``unit=``).
"""

from __future__ import annotations

import re

import numpy as np

from rsm.decay.readers.text import (
    build_trace,
    keep_last_per_key,
    located,
    numeric_rows,
    pick_column,
)
from rsm.decay.trace import Trace

_QUOTED = re.compile(r'"([^"]*)"')


def looks_like(lines: list[str]) -> bool:
    """Quoted name line, then a parenthesised tuple of quoted names on line 3."""
    head = [ln.strip() for ln in lines[:3]]
    return (len(head) == 3 and head[0].startswith('"') and head[2].startswith("(")
            and '"' in head[2])


def parse(path: str, lines: list[str], time: str | int | None = None,
          signal: str | int | None = None, unit: str | None = None) -> Trace:
    """Read a transient report file; see the module docstring for the layout."""
    if len(lines) < 3 or not looks_like(lines):
        raise located(path, 1, None, 'not a Fluent report file (expected a quoted name, an '
                      'abbreviated header and a ("col" "col" ...) tuple on line 3)')
    tup = lines[2].strip()
    if not tup.endswith(")"):
        raise located(path, 3, len(tup), "column tuple is not closed with ')'")
    names = _QUOTED.findall(tup)
    if len(names) < 2:
        raise located(path, 3, None, f"column tuple names {len(names)} column(s); need an "
                      "index or time column and a value column")
    if names[0].lower() == "iteration" and "flow-time" not in names:
        raise located(path, 3, 1, "steady report file (indexed by 'Iteration', no "
                      "'flow-time'): a decay needs a transient run's report file")
    body = [(i, ln) for i, ln in enumerate(lines[3:], 4) if ln.strip()]
    if not body:
        raise located(path, 4, None, "no data rows after the header")
    data = numeric_rows(path, body, names)
    if "flow-time" in names:
        default_time = names.index("flow-time")
    elif time is None:
        raise located(path, 3, None, f"no 'flow-time' column in {names}; add flow-time to the "
                      "report file or pass time=COLUMN")
    else:
        default_time = None
    ti = pick_column(path, names, time, "time", default_time)
    index_col = 0 if names[0].lower() in ("time step", "time-step", "iteration") else None
    values = [i for i in range(len(names)) if i not in (ti, index_col)]
    if not values and signal is None:
        raise located(path, 3, None, f"degenerate report file: columns {names} hold no value "
                      "column")
    xi = pick_column(path, names, signal, "signal", values[0] if values else None)
    key = data[:, index_col] if index_col is not None else data[:, ti]
    idx, dropped = keep_last_per_key(key)
    meta = {"report": _QUOTED.findall(lines[0])[:1], "channel": names[xi], "channels": names,
            "duplicates_removed": dropped, "rows_read": int(data.shape[0])}
    meta["report"] = meta["report"][0] if meta["report"] else ""
    lineno = np.array([k for k, _ in body])[: data.shape[0]]
    return build_trace(path, data[idx, ti], data[idx, xi], "s", "", unit, "fluent", meta,
                       lineno[idx], ti)
