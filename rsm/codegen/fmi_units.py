"""Unit strings of a model file → FMI ``<Unit>`` definitions (SI base-unit exponents).

A factor's unit (``mm``, ``kg/m^3``, ``Pa*s^n``) is free text. FMI 2.0 names
each unit and may say what it is in SI base units: ``value_SI = factor·value``
with integer exponents of kg, m, s, A, K, mol, cd and rad. Each symbol of a
product or quotient is read by the project's one unit registry,
:func:`rsm.units.parse` (``mm`` → 0.001 m, ``kPa`` → 1000 Pa, case-sensitive SI
prefixes); a unit that does not parse into SI base units (``Pa*s^n``: the
exponent is the fluid's flow index) keeps its name with no base-unit
definition, which FMI allows.

Examples
--------
>>> fmi_unit("kg/m^3")
FmiUnit(name='kg/m^3', exponents={'kg': 1, 'm': -3}, factor=1.0)
>>> fmi_unit("mm").factor
0.001
>>> fmi_unit("Pa*s^n").exponents is None
True
"""

from __future__ import annotations

from dataclasses import dataclass

from rsm.units import BASE, parse


@dataclass(frozen=True)
class FmiUnit:
    """One ``<Unit>``: its name (the model's unit string) and, when known, SI base exponents."""

    name: str
    exponents: dict[str, int] | None
    factor: float = 1.0


def fmi_unit(text: str) -> FmiUnit:
    """The FMI unit for a model's unit string (see the module docstring).

    >>> fmi_unit("m/s^2").exponents
    {'m': 1, 's': -2}
    >>> fmi_unit("%")
    FmiUnit(name='%', exponents={}, factor=0.01)
    """
    parsed = parse(text)
    if parsed is None or not set(parsed.exponents) <= set(BASE):
        return FmiUnit(text, None)
    return FmiUnit(text, {k: parsed.exponents[k] for k in BASE if parsed.exponents.get(k)},
                   parsed.factor)
