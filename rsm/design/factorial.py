"""Full and fractional factorial designs (generator algebra: :mod:`rsm.design.generators`).

A fractional two-level cube is written with generators over the factor names,
e.g. ``"v=dmin*tau*kappa*rho"`` (``v`` is set to the product of the other four:
the 2^(5-1) half fraction with defining relation I = dmin*tau*kappa*rho*v).
The pydoe word form (``"a b c d abcd"``) is accepted too. ``fraction="V"``
(or ``"III"``, ``"IV"``, ... or an int) asks for the smallest fraction of that
resolution, found by :func:`pydoe.fracfact_by_res`.

Points come in Yates standard order: base factors as a full factorial with
the first factor changing fastest, generated columns as products.

Examples
--------
>>> names = ("dmin", "tau", "kappa", "rho", "v")
>>> gens = resolve_fraction("V", names)
>>> gens
'v=dmin*tau*kappa*rho'
>>> resolution(gens, names)
5
>>> two_level_cube(names, gens).shape
(16, 5)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import pydoe

from rsm.design.design import Design, build, check_count, check_design_size
from rsm.design.generators import Generator, format_generators, parse_generators, resolution
from rsm.errors import RsmError
from rsm.factors import Factor, check_factors

_ROMAN = {"III": 3, "IV": 4, "V": 5, "VI": 6, "VII": 7, "VIII": 8}



def factorial(
    factors: Sequence[Factor],
    levels: int = 2,
    fraction: str | int | None = None,
    center: int = 0,
    replicates: int = 1,
    randomize: bool = True,
    seed: int | None = None,
) -> Design:
    """Full factorial (any number of levels) or fractional two-level factorial design.

    Parameters
    ----------
    factors:
        The factors; their low/high are the -1/+1 levels.
    levels:
        Levels per factor for a full factorial (equally spaced from low to high).
    fraction:
        ``None`` for the full factorial; a resolution (``"III"``, ``"IV"``, ``"V"``, ... or an
        int) for the smallest regular fraction of it; or generators such as
        ``"v=dmin*tau*kappa*rho"``. Two-level designs only.
    center:
        Centre points added after the factorial points.
    replicates:
        Copies of the whole design (points and centres).
    randomize, seed:
        Randomise the run order reproducibly from ``seed``.

    Examples
    --------
    >>> from rsm import Factor
    >>> fs = [Factor(n, -1, 1) for n in ("A", "B", "C", "D")]
    >>> d = factorial(fs, fraction="D=A*B*C", randomize=False)
    >>> d.n_runs, d.resolution
    (8, 4)
    >>> d.aliases[:2]
    ['A = B*C*D', 'B = A*C*D']
    """
    factors = check_factors(factors)
    names = tuple(f.name for f in factors)
    levels = check_count(levels, "levels", minimum=2)
    center = check_count(center, "center")
    replicates = check_count(replicates, "replicates", minimum=1)
    if levels == 2:
        generators = resolve_fraction(fraction, names)
        points = two_level_cube(names, generators, copies=replicates)
    elif fraction is not None:
        raise RsmError(f"fraction is for two-level designs; use levels=2 (got levels={levels})")
    else:
        generators = None
        check_design_size((float(levels) ** len(names) + center) * replicates, len(names),
                          f"a {levels}-level factorial of {len(names)} factors")
        grid = np.linspace(-1.0, 1.0, levels)
        points = np.array(list(itertools.product(grid, repeat=len(names))))[:, ::-1]
    one = np.vstack([points, np.zeros((center, len(names)))])
    return build(
        factors, np.tile(one, (replicates, 1)), None, "factorial", randomize, seed,
        generators=generators,
        resolution=resolution(generators, names) if generators else None,
        center_points=(center * replicates,),
        info={"levels": levels, "replicates": replicates},
    )


def resolve_fraction(fraction: str | int | None, names: Sequence[str]) -> str | None:
    """Canonical generators (``"v=dmin*tau*kappa*rho"``) for a fraction spec, None for full."""
    names = tuple(names)
    if fraction is None:
        return None
    res = fraction if isinstance(fraction, int) else _ROMAN.get(str(fraction).strip().upper())
    if res is not None:
        if isinstance(res, bool) or res < 3:
            raise RsmError(f"resolution {fraction!r} must be III or higher")
        try:
            matrix = pydoe.fracfact_by_res(len(names), int(res))
        except ValueError as exc:
            raise RsmError(f"no {len(names)}-factor fraction of resolution {res}: {exc}") from exc
        gens = _generators_of_matrix(matrix)
    else:
        gens = parse_generators(str(fraction), names)
    return format_generators(gens, names) if gens else None


def _generators_of_matrix(matrix: np.ndarray) -> list[Generator]:
    """Recover generators from a regular two-level fraction (columns = +-products of base)."""
    products: dict[tuple, tuple[int, ...]] = {(1.0,) * matrix.shape[0]: ()}
    base: list[int] = []
    gens: list[Generator] = []
    for j in range(matrix.shape[1]):
        col = tuple(matrix[:, j])
        neg = tuple(-v for v in col)
        if col in products or neg in products:
            members = products[col] if col in products else products[neg]
            gens.append((j, 1 if col in products else -1, tuple(sorted(members))))
            continue
        base.append(j)
        products.update(
            {tuple(np.multiply(p, col)): (*m, j) for p, m in list(products.items())}
        )
    return gens


def two_level_cube(names: Sequence[str], generators: str | None, copies: int = 1
                   ) -> np.ndarray:
    """Coded +-1 points of the full or fractional cube in Yates order.

    Its size (``copies`` of it will be built) is checked first (:mod:`rsm.limits`).
    """
    k = len(names)
    gens = parse_generators(generators, names) if generators else []
    generated = {t for t, _, _ in gens}
    base = [j for j in range(k) if j not in generated]
    m = len(base)
    check_design_size(2.0**m * copies, k, f"a two-level cube of {k} factors")
    bits = (np.arange(2**m)[:, None] >> np.arange(m)) & 1
    cube = np.empty((2**m, k))
    cube[:, base] = 2.0 * bits - 1.0
    for target, sign, members in gens:
        cube[:, target] = sign * np.prod(cube[:, list(members)], axis=1)
    return cube
