"""Which reader a file needs, from its first lines (decay-analysis notes §2.5)."""

from __future__ import annotations

from rsm.decay.readers import fluent, laser, mechanical, openfoam, syscoupling

#: formats in the order they are tried; "delimited" is the fallback
FORMATS = ("openfoam", "fluent", "syscoupling", "mechanical", "laser", "delimited")


def detect(lines: list[str]) -> str:
    """Format name for a file whose text lines are ``lines``.

    Examples
    --------
    >>> detect(['"r-rfile"', '"Time Step" "r etc.."', '("Time Step" "r" "flow-time")'])
    'fluent'
    >>> detect(["Iteration,Step,Time,Force (Sum): Fluid x"])
    'syscoupling'
    >>> detect(["\\tTime [s]\\tX Axis [mm]"]), detect(["t;x", "0;1"])
    ('mechanical', 'delimited')
    >>> detect(["# Force", "# Time\\t(total_x total_y total_z)", "0.1\\t(1 0 0)"])
    'openfoam'
    """
    if openfoam.looks_like(lines):
        return "openfoam"
    if fluent.looks_like(lines):
        return "fluent"
    if syscoupling.looks_like(lines):
        return "syscoupling"
    if mechanical.looks_like(lines):
        return "mechanical"
    if laser.looks_like(lines):
        return "laser"
    return "delimited"
