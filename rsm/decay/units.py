"""Unit strings of export files → SI scale factors (the only place units are converted)."""

from __future__ import annotations

import re

from rsm.errors import RsmError

#: unit as written in a header → (SI unit, factor to multiply by)
_SI = {
    "m": ("m", 1.0),
    "mm": ("m", 1e-3),
    "cm": ("m", 1e-2),
    "um": ("m", 1e-6),
    "µm": ("m", 1e-6),
    "μm": ("m", 1e-6),
    "in": ("m", 0.0254),
    "ft": ("m", 0.3048),
    "s": ("s", 1.0),
    "sec": ("s", 1.0),
    "ms": ("s", 1e-3),
    "us": ("s", 1e-6),
    "µs": ("s", 1e-6),
    "n": ("N", 1.0),
    "kn": ("N", 1e3),
    "pa": ("Pa", 1.0),
    "kpa": ("Pa", 1e3),
    "mpa": ("Pa", 1e6),
    "rad": ("rad", 1.0),
    "deg": ("rad", 0.017453292519943295),
    "rad/s": ("rad/s", 1.0),
    "m/s": ("m/s", 1.0),
    "mm/s": ("m/s", 1e-3),
    "m/s^2": ("m/s^2", 1.0),
    "m/s²": ("m/s^2", 1.0),
    "mm/s^2": ("m/s^2", 1e-3),
    "mm/s²": ("m/s^2", 1e-3),
}

_UNIT_IN_HEADER = re.compile(r"(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*")


def to_si(unit: str) -> tuple[str, float]:
    """SI unit and factor for ``unit``; an unknown unit is kept as-is with factor 1.

    Examples
    --------
    >>> to_si("mm")
    ('m', 0.001)
    >>> to_si("degC")
    ('degC', 1.0)
    """
    key = unit.strip()
    hit = _SI.get(key) or _SI.get(key.lower())
    return hit if hit else (key, 1.0)


def is_known(unit: str) -> bool:
    """Whether ``unit`` is one of the units :func:`to_si` converts.

    Examples
    --------
    >>> is_known("m/s"), is_known("degC")
    (True, False)
    """
    key = unit.strip()
    return key in _SI or key.lower() in _SI


def given_unit(unit: str) -> str:
    """A unit the user names (``--unit``) must be one this module converts.

    A unit written in a file's header may be anything (it is kept as it is); a unit a
    user types is a promise about the data, so a typo or ``furlong`` is refused.

    >>> given_unit("mm")
    'mm'
    >>> given_unit("furlong")
    Traceback (most recent call last):
    ...
    rsm.errors.RsmError: unit 'furlong' is not one drillrsm converts; use one of m, mm, ...
    """
    if not isinstance(unit, str) or not is_known(unit):
        raise RsmError(f"unit {unit!r} is not one drillrsm converts; use one of "
                       f"{', '.join(_SI)}")
    return unit


def time_factor(unit: str, where: str) -> float:
    """Factor turning a time column in ``unit`` into seconds; refuses non-time units.

    Examples
    --------
    >>> time_factor("ms", "f.csv")
    0.001
    """
    if not unit:
        return 1.0
    si, factor = to_si(unit)
    if si != "s":
        raise RsmError(f"{where}: time column unit {unit!r} is not a time unit (s, ms, us)")
    return factor


def split_header(name: str) -> tuple[str, str]:
    """``"X Axis [mm]"`` → ``("X Axis", "mm")``; ``"t (s)"`` → ``("t", "s")``.

    Examples
    --------
    >>> split_header("Time [s]")
    ('Time', 's')
    >>> split_header("flow-time")
    ('flow-time', '')
    """
    m = _UNIT_IN_HEADER.fullmatch(name.strip())
    if m and m.group(1):
        return m.group(1).strip(), m.group(2).strip()
    return name.strip(), ""
