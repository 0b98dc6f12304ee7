"""Unit strings of a model file → FMI ``<Unit>`` definitions (SI base-unit exponents).

A factor's unit (``mm``, ``kg/m^3``, ``Pa*s^n``) is free text. FMI 2.0 names
each unit and may say what it is in SI base units: ``value_SI = factor·value``
with integer exponents of kg, m, s, A, K, mol, cd and rad. Each symbol of a
product or quotient is converted by the project's one unit table,
:func:`rsm.decay.units.to_si` (``mm`` → 0.001 m, ``kPa`` → 1000 Pa), then
expanded into base units; a unit that does not parse that way (``Pa*s^n``: the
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

import re
from collections import Counter
from dataclasses import dataclass

from rsm.decay.units import to_si

#: SI base units in the order of FMI's ``<BaseUnit>`` attributes.
BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")

#: SI symbols (as :func:`to_si` returns them, or written directly) → base exponents and
#: factor; ``%`` and ``1`` are dimensionless.
_SI_SYMBOLS: dict[str, tuple[dict[str, int], float]] = {
    "m": ({"m": 1}, 1.0),
    "s": ({"s": 1}, 1.0),
    "kg": ({"kg": 1}, 1.0),
    "g": ({"kg": 1}, 1e-3),
    "A": ({"A": 1}, 1.0),
    "K": ({"K": 1}, 1.0),
    "mol": ({"mol": 1}, 1.0),
    "cd": ({"cd": 1}, 1.0),
    "rad": ({"rad": 1}, 1.0),
    "N": ({"kg": 1, "m": 1, "s": -2}, 1.0),
    "Pa": ({"kg": 1, "m": -1, "s": -2}, 1.0),
    "J": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "W": ({"kg": 1, "m": 2, "s": -3}, 1.0),
    "Hz": ({"s": -1}, 1.0),
    "%": ({}, 0.01),
    "1": ({}, 1.0),
}

#: Prefixed symbols whose case matters where :func:`to_si` ignores it (mPa is not MPa).
_CASE_SENSITIVE = {"mPa": ({"kg": 1, "m": -1, "s": -2}, 1e-3)}

_SUPERSCRIPT = {"²": 2, "³": 3}
_TOKEN = re.compile(r"\s*(?:(?P<sym>[A-Za-z%µμ]+|1)(?:\^(?P<exp>[+-]?\d+)|(?P<sup>[²³]))?"
                    r"|(?P<op>[*/·.()]))")


@dataclass(frozen=True)
class FmiUnit:
    """One ``<Unit>``: its name (the model's unit string) and, when known, SI base exponents."""

    name: str
    exponents: dict[str, int] | None
    factor: float = 1.0


def _symbol(text: str) -> tuple[Counter, float] | None:
    if text in _SI_SYMBOLS:
        exps, factor = _SI_SYMBOLS[text]
        return Counter(exps), factor
    if text in _CASE_SENSITIVE:
        exps, factor = _CASE_SENSITIVE[text]
        return Counter(exps), factor
    si, scale = to_si(text)
    if si == text or si not in _SI_SYMBOLS:
        return None
    exps, factor = _SI_SYMBOLS[si]
    return Counter(exps), factor * scale


def _parse(text: str) -> tuple[Counter, float] | None:
    """Base exponents and factor of a product/quotient of symbols; None when unknown."""
    pos, tokens = 0, []
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            return None
        tokens.append(m)
        pos = m.end()
        if text[pos:].strip() == "":
            break
    return _product(tokens, 0, top=True)


def _product(tokens: list, i: int, top: bool):
    exps: Counter = Counter()
    factor, sign = 1.0, 1
    while i < len(tokens):
        m = tokens[i]
        op = m.group("op")
        if op == ")":
            return None if top else (exps, factor, i + 1)
        if op in ("*", "·", "."):
            sign, i = 1, i + 1
            continue
        if op == "/":
            sign, i = -1, i + 1
            continue
        if op == "(":
            inner = _product(tokens, i + 1, top=False)
            if inner is None:
                return None
            sub, sub_factor, i = inner
        else:
            hit = _symbol(m.group("sym"))
            if hit is None:
                return None
            power = int(m.group("exp")) if m.group("exp") else _SUPERSCRIPT.get(
                m.group("sup"), 1)
            sub = Counter({k: v * power for k, v in hit[0].items()})
            sub_factor = hit[1] ** power
            i += 1
        for k, v in sub.items():
            exps[k] += sign * v
        factor *= sub_factor**sign
        sign = 1
    return (exps, factor) if top else None


def fmi_unit(text: str) -> FmiUnit:
    """The FMI unit for a model's unit string (see the module docstring).

    >>> fmi_unit("m/s^2").exponents
    {'m': 1, 's': -2}
    >>> fmi_unit("%")
    FmiUnit(name='%', exponents={}, factor=0.01)
    """
    parsed = _parse(text.strip()) if text.strip() else None
    if parsed is None:
        return FmiUnit(text, None)
    exps, factor = parsed
    # 15 digits: g/cm^3 is 1000, not the 999.9999999999998 of 1e-3 / (1e-2)**3.
    return FmiUnit(text, {k: exps[k] for k in BASE if exps.get(k)}, float(f"{factor:.15g}"))
