"""Readers for decay traces; :func:`read` picks one from the file's first lines.

One module per format: :mod:`.openfoam`, :mod:`.fluent`, :mod:`.syscoupling`,
:mod:`.mechanical`, :mod:`.laser`, :mod:`.delimited`; :mod:`.detect` chooses.
An OpenFOAM case folder stands for its motion (else force) history. Every reader returns
a :class:`~rsm.decay.Trace` in SI units (original units in ``meta``) and
raises :class:`rsm.RsmError` naming the file, line and column on bad input.
"""

from __future__ import annotations

import os

from rsm.decay.readers import delimited, fluent, laser, mechanical, openfoam, syscoupling
from rsm.decay.readers.detect import FORMATS, detect
from rsm.decay.readers.text import DecayReadWarning, read_lines
from rsm.decay.trace import Trace
from rsm.errors import RsmError
from rsm.units import given_unit

_PARSERS = {
    "openfoam": openfoam.parse,
    "fluent": fluent.parse,
    "syscoupling": syscoupling.parse,
    "mechanical": mechanical.parse,
    "laser": laser.parse,
    "delimited": delimited.parse,
}


def read(
    path: str | os.PathLike,
    format: str = "auto",
    time: str | int | None = None,
    signal: str | int | None = None,
    unit: str | None = None,
) -> Trace:
    """Read a decay trace.

    Parameters
    ----------
    path : the export file, or an OpenFOAM case folder (its
        ``postProcessing`` motion history, else its force history).
    format : ``"auto"`` (detect from the first lines) or one of ``"openfoam"``,
        ``"fluent"``, ``"syscoupling"``, ``"mechanical"``, ``"laser"``, ``"delimited"``.
    time, signal : column by name (exact or unique substring) or 0-based index;
        defaults per format (e.g. Fluent ``flow-time`` and the first value column).
    unit : unit of the signal when the file has none or has it wrong
        (``"mm"`` → values are scaled to metres).

    Returns
    -------
    Trace with ``t`` in s and ``x`` in SI; ``meta`` holds the channel,
    original units, solver step, duplicates removed, dropouts, ...

    Examples
    --------
    >>> import tempfile, pathlib
    >>> tmp = tempfile.TemporaryDirectory()
    >>> p = pathlib.Path(tmp.name) / "probe.csv"
    >>> _ = p.write_text("time [s];x [mm]\\n0,0;1,5\\n0,1;-1,2\\n0,2;0,9\\n")
    >>> tr = read(p)
    >>> [round(float(v), 9) for v in tr.x], tr.unit, tr.meta["original_unit"]
    ([0.0015, -0.0012, 0.0009], 'm', 'mm')
    >>> tmp.cleanup()
    """
    name = os.fspath(path)
    if os.path.isdir(name):
        name = os.fspath(openfoam.history_file(name))
    if format != "auto" and format not in _PARSERS:
        raise RsmError(f"{name}: format {format!r} unknown; use auto or one of {FORMATS}")
    if unit is not None:
        try:
            given_unit(unit)
        except RsmError as exc:
            raise RsmError(f"{name}: {exc}") from exc
    lines = read_lines(name)
    fmt = detect(lines) if format == "auto" else format
    return _PARSERS[fmt](name, lines, time=time, signal=signal, unit=unit)


__all__ = ["read", "detect", "FORMATS", "DecayReadWarning"]
