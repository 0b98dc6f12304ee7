"""Size limits: anything a user's number can make huge is estimated before it is built.

A sweep grid, a simulation's output samples, a factorial's runs, an optimal
design's model matrix and a term's degree all grow with numbers a user types.
Each site estimates what it is about to allocate and calls :func:`check_size`,
which refuses above a limit with the estimate, the limit and how to raise it —
instead of a ``MemoryError`` traceback, or the kernel killing the process.

=============== ============================ ===================== ===================
limit           what it bounds               default               raise it with
=============== ============================ ===================== ===================
``memory``      estimated bytes of one array 2 GiB (2147483648)    ``DRILLRSM_MAX_MEMORY``
                or table built from input
``term_degree`` total degree of a model term 12                    ``DRILLRSM_MAX_DEGREE``
=============== ============================ ===================== ===================

The environment variables hold plain numbers (``DRILLRSM_MAX_MEMORY=8e9``); in
Python, :func:`raised` lifts a limit for a block of code.

Examples
--------
>>> check_size("the sweep grid (10 points)", 10 * 1024)
>>> check_size("the sweep grid (1e9 points)", 1e9 * 1024)
Traceback (most recent call last):
...
rsm.errors.RsmError: the sweep grid (1e9 points) would need about 1.02e+12 bytes, above the ...
>>> with raised(memory=2e12):
...     check_size("the sweep grid (1e9 points)", 1e9 * 1024)
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Iterator

from rsm.errors import RsmError

#: Default of each limit, and the environment variable that overrides it.
DEFAULTS = {"memory": 2.0**31, "term_degree": 12.0}
ENVIRONMENT = {"memory": "DRILLRSM_MAX_MEMORY", "term_degree": "DRILLRSM_MAX_DEGREE"}
UNITS = {"memory": "bytes", "term_degree": ""}
_MEASURE = {"memory": "would need about", "term_degree": "has degree"}

_overrides: dict[str, float] = {}


def limit(name: str) -> float:
    """The current value of limit ``name`` (an override, else the environment, else the default)."""
    if name in _overrides:
        return _overrides[name]
    text = os.environ.get(ENVIRONMENT[name], "").strip()
    if not text:
        return DEFAULTS[name]
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value > 0:
        raise RsmError(f"environment variable {ENVIRONMENT[name]}={text!r} must be a positive "
                       f"number ({UNITS[name] or 'a count'}), e.g. {DEFAULTS[name]:g}")
    return value


def check_size(what: str, estimate: float, name: str = "memory",
               error: type[Exception] = RsmError) -> None:
    """Refuse (raise ``error``) when ``estimate`` exceeds limit ``name``.

    ``what`` names the thing and the input that sized it (``"--grid rpm=0:1e9:1
    (1e9 points)"``); the message adds the estimate, the limit and how to raise it.
    """
    cap = limit(name)
    if not estimate <= cap:  # NaN or inf estimates are refused too
        unit = f" {UNITS[name]}" if UNITS[name] else ""
        raise error(
            f"{what} {_MEASURE[name]} {estimate:.3g}{unit}, above the {name} limit of "
            f"{cap:.3g}{unit}; ask for less, or raise the limit with the environment "
            f"variable {ENVIRONMENT[name]}={_suggest(estimate)} (rsm.limits.raised() in Python)"
        )


def _suggest(estimate: float) -> str:
    if not math.isfinite(estimate):
        return "<number>"
    return f"{estimate * 1.1:.2g}" if estimate > 1e6 else str(math.ceil(estimate))


@contextlib.contextmanager
def raised(**limits: float) -> Iterator[None]:
    """Use other limits inside a ``with`` block (``raised(memory=8e9, term_degree=20)``)."""
    unknown = sorted(set(limits) - set(DEFAULTS))
    if unknown:
        raise RsmError(f"unknown limits {unknown}; the limits are {sorted(DEFAULTS)}")
    saved = dict(_overrides)
    _overrides.update({k: float(v) for k, v in limits.items()})
    try:
        yield
    finally:
        _overrides.clear()
        _overrides.update(saved)
