"""Laser displacement-sensor logs (Acuity AR200/AR100-style CSV exports).

No vendor layout is hard-coded (none was found, see decay-analysis notes
§2.4): the file is read as delimited text with a time column and a
distance column, units from the header. What is sensor-specific:

* when the target is lost the sensor sends exact **zeros**, and its
  "Results Lock" repeats the last valid value for a while: zeros and runs of
  ≥ ``STUCK_RUN`` identical values (all but the first) are **dropouts**,
  removed from the trace and counted in ``meta["dropouts"]``;
* the sensor measures absolute distance, so the **stand-off** (median
  distance) is subtracted and kept in ``meta["stand_off"]`` (SI).
"""

from __future__ import annotations

import re

import numpy as np

from rsm.decay.readers.delimited import default_time, read_table, trace_from_table, value_columns
from rsm.decay.readers.text import pick_column
from rsm.decay.trace import Trace
from rsm.errors import RsmError
from rsm.units import to_si

STUCK_RUN = 5
_HINT = re.compile(r"laser|acuity|ar ?[12]00|accurange|distance", re.I)


def looks_like(lines: list[str]) -> bool:
    """A laser-sensor name (Acuity AR100/AR200, AccuRange) or "distance" in the first 20 lines."""
    return any(_HINT.search(ln) for ln in lines[:20])


def dropouts(x: np.ndarray, run: int = STUCK_RUN) -> np.ndarray:
    """Mask of dropout samples: exact zeros, and repeats in runs of ≥ ``run`` equal values.

    Examples
    --------
    >>> dropouts(np.array([1.0, 0.0, 2.0, 3, 3, 3, 3, 3, 4])).astype(int).tolist()
    [0, 1, 0, 0, 1, 1, 1, 1, 0]
    """
    bad = x == 0.0
    change = np.concatenate([[True], x[1:] != x[:-1]])
    starts = np.nonzero(change)[0]
    lengths = np.diff(np.concatenate([starts, [x.size]]))
    for s, n in zip(starts, lengths, strict=True):
        if n >= run:
            bad[s + 1 : s + n] = True
    return bad


def parse(path: str, lines: list[str], time: str | int | None = None,
          signal: str | int | None = None, unit: str | None = None) -> Trace:
    """Read a laser log; see the module docstring."""
    tab = read_table(path, lines)
    ti = pick_column(path, tab.names, time, "time", default_time(tab.names))
    values = value_columns(tab.names, ti)
    dist = [i for i in values if re.search(r"dist|disp|position|height", tab.names[i], re.I)]
    xi = pick_column(path, tab.names, signal, "signal", (dist or values or [None])[0])
    raw = tab.data[:, xi]
    bad = dropouts(raw)
    keep = ~bad
    if keep.sum() < 3:
        raise RsmError(f"{path}: {int(bad.sum())} of {raw.size} samples are dropouts (zeros or "
                       "stuck values); the sensor did not see the target")
    stand_off = float(np.median(raw[keep]))
    src_unit = unit if unit is not None else tab.units[xi]
    factor = to_si(src_unit)[1] if src_unit else 1.0
    t_all = tab.data[:, ti]
    meta = {"dropouts": int(bad.sum()), "dropout_times": t_all[bad][:50].tolist(),
            "stand_off": stand_off * factor}
    return trace_from_table(path, tab, ti, xi, unit, "laser", meta, keep=keep,
                            x=raw[keep] - stand_off)
