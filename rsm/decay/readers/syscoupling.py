"""ANSYS System Coupling chart CSV (``<working dir>/SyC/<interface>.csv``).

Header ``Iteration,Step,Time,<series...>`` (transient); one row per coupling
iteration, several per step: the last iteration of each step is the time
history (as PySystemCoupling's ``_process_timestep_data`` does). A steady
chart (``Iteration,Step,<series...>``) is refused. Series are chosen by name
(exact or unique substring); by default the first that is not a
``Data Transfer Convergence`` series.
"""

from __future__ import annotations

import numpy as np

from rsm.decay.readers.text import (
    build_trace,
    keep_last_per_key,
    located,
    numeric_rows,
    pick_column,
)
from rsm.decay.trace import Trace

_CONVERGENCE = "Data Transfer Convergence"


def looks_like(lines: list[str]) -> bool:
    """The first non-blank line starts ``Iteration,Step``."""
    first = next((ln for ln in lines if ln.strip()), "")
    return first.replace(" ", "").lower().startswith("iteration,step")


def parse(path: str, lines: list[str], time: str | int | None = None,
          signal: str | int | None = None, unit: str | None = None) -> Trace:
    """Read a transient chart CSV; see the module docstring."""
    start = next((i for i, ln in enumerate(lines) if ln.strip()), None)
    if start is None or not looks_like(lines):
        raise located(path, 1, 1, "not a System Coupling chart (header must start "
                      "'Iteration,Step')")
    names = [n.strip() for n in lines[start].split(",")]
    if len(names) < 3 or names[2].lower() != "time":
        raise located(path, start + 1, 3, "steady System Coupling chart (no 'Time' column): "
                      "a decay needs a transient coupled run")
    series = [i for i in range(3, len(names)) if not names[i].startswith(_CONVERGENCE)]
    body = [(i, ln) for i, ln in enumerate(lines[start + 1:], start + 2) if ln.strip()]
    if not body:
        raise located(path, start + 2, None, "no data rows after the header")
    data = numeric_rows(path, body, names, delim=",")
    ti = pick_column(path, names, time, "time", 2)
    xi = pick_column(path, names, signal, "signal", series[0] if series else None)
    # Rows are in iteration order: the last row of each step is its converged value.
    idx, dropped = keep_last_per_key(data[:, 1])
    meta = {"channel": names[xi], "channels": names, "iterations_dropped": dropped,
            "steps": int(idx.size)}
    lineno = np.array([k for k, _ in body])[: data.shape[0]]
    return build_trace(path, data[idx, ti], data[idx, xi], "s", "", unit, "syscoupling", meta,
                       lineno[idx], ti)
