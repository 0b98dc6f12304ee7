"""Central composite designs: a two-level cube, 2k axial points at distance alpha, centres.

Axial distances (coded units; F = cube points of one replicate, k = factors):

* ``"rotatable"``: alpha = F^(1/4) (Box & Hunter 1957; Myers, Montgomery & Anderson-Cook,
  RSM 3e, §8.2; NIST/SEMATECH e-Handbook 5.3.3.6.1) — sqrt(2) for 2 factors, 2 for the
  16-run half fraction of 5 factors.
* ``"orthogonal"`` (orthogonal quadratic): alpha = (F (sqrt(N) - sqrt(F))^2 / 4)^(1/4)
  with N all runs of one replicate (Myers et al. RSM 3e, §8.2).
* ``"orthogonal-blocks"``: with ``blocks=True``, the block effect is orthogonal to the
  model when alpha = sqrt(F (2k + n_a) / (2 (F + n_c))), n_c / n_a centre points in the
  cube / axial block (Myers et al. RSM 3e, §8.3; Box & Hunter 1957).
* ``"spherical"``: sqrt(k); ``"practical"``: k^(1/4); ``"face"``: 1; or a number.

``face="faced"`` puts the axial points on the faces (alpha = 1); ``"inscribed"``
shrinks the cube by 1/alpha so the axial points sit at the factor limits.

Examples
--------
>>> from rsm import Factor
>>> d = central_composite([Factor("A", -1, 1), Factor("B", -1, 1)], randomize=False)
>>> d.n_runs, d.alpha == 2 ** 0.5
(13, True)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np

from rsm.design.design import Design, build, check_count
from rsm.design.factorial import resolve_fraction, two_level_cube
from rsm.design.generators import resolution
from rsm.errors import RsmError
from rsm.factors import Factor, check_factors

ALPHAS = ("rotatable", "orthogonal", "orthogonal-blocks", "spherical", "practical", "face")
FACES = ("circumscribed", "faced", "inscribed")


def central_composite(
    factors: Sequence[Factor],
    alpha: str | float | None = None,
    face: str = "circumscribed",
    fraction: str | int | None = None,
    center: int | tuple[int, int] | None = None,
    blocks: bool = False,
    replicates: int = 1,
    randomize: bool = True,
    seed: int | None = None,
) -> Design:
    """Central composite design in standard order: cube (Yates), axial (-a, +a per factor), centres.

    Parameters
    ----------
    factors:
        Two or more factors; low/high are the cube (+-1) levels, except for
        ``face="inscribed"`` where they are the axial levels.
    alpha:
        One of ``"rotatable"`` (default), ``"orthogonal"``, ``"orthogonal-blocks"``,
        ``"spherical"``, ``"practical"``, ``"face"`` or a positive number. Must be
        ``None``, ``"face"`` or 1 with ``face="faced"``.
    face:
        ``"circumscribed"``, ``"faced"`` or ``"inscribed"``.
    fraction:
        ``None`` (full cube), ``"V"`` (the smallest resolution-V fraction, e.g. the
        16-run half fraction of 5 factors) or generators such as ``"v=dmin*tau*kappa*rho"``.
    center:
        Centre points. An int is the total (unblocked; all after the axial points) or the
        count in each block (``blocks=True``); a pair ``(cube, axial)`` puts that many after
        the cube and after the axial points. Default: 5 for 2 factors (Montgomery DAE
        Example 11.2), 6 otherwise; blocked (3, 3) (Myers et al. Table 7.6, ChemReact).
    blocks:
        Two blocks: the cube with its centres, then the axial points with theirs.
    replicates:
        Copies of the whole design (each copy its own pair of blocks when blocked).
    randomize, seed:
        Randomise the run order within blocks, reproducibly from ``seed``.

    Examples
    --------
    >>> from rsm import Factor
    >>> fs = [Factor(n, -1, 1) for n in ("dmin", "tau", "kappa", "rho", "v")]
    >>> d = central_composite(fs, fraction="V", center=6, seed=1)
    >>> d.n_runs, d.alpha, d.generators
    (32, 2.0, 'v=dmin*tau*kappa*rho')
    """
    factors = check_factors(factors)
    names = tuple(f.name for f in factors)
    k = len(factors)
    if k < 2:
        raise RsmError("a central composite design needs at least 2 factors")
    if face not in FACES:
        raise RsmError(f"face must be one of {list(FACES)}, got {face!r}")
    replicates = check_count(replicates, "replicates", minimum=1)
    n_cube_center, n_axial_center = _center_counts(center, k, blocks)
    generators = resolve_fraction(fraction, names)
    cube = two_level_cube(names, generators, copies=replicates)
    n_runs = len(cube) + 2 * k + n_cube_center + n_axial_center
    value, alpha_name = axial_distance(
        alpha, face, k, len(cube), n_runs, (n_cube_center, n_axial_center) if blocks else None
    )
    axial = np.zeros((2 * k, k))
    for j in range(k):
        axial[2 * j, j], axial[2 * j + 1, j] = -1.0, 1.0
    if face == "inscribed":
        cube = cube / value
    else:
        axial = axial * value
    one = [cube, np.zeros((n_cube_center, k)), axial, np.zeros((n_axial_center, k))]
    sizes = [len(cube) + n_cube_center, 2 * k + n_axial_center]
    coded, block = [], []
    for rep in range(replicates):
        coded.extend(one)
        first = 2 * rep + 1 if blocks else 1
        block.extend([first] * sizes[0] + [first + 1 if blocks else 1] * sizes[1])
    centers = (n_cube_center, n_axial_center) * replicates if blocks else (
        (n_cube_center + n_axial_center) * replicates,
    )
    return build(
        factors, np.vstack(coded), block, "central-composite", randomize, seed,
        alpha=value, generators=generators,
        resolution=resolution(generators, names) if generators else None,
        center_points=centers,
        info={"alpha_name": alpha_name, "face": face, "replicates": replicates,
              "cube_points": len(cube)},
    )


def _center_counts(center, k: int, blocks: bool) -> tuple[int, int]:
    """(centres after the cube, centres after the axial points)."""
    if center is None:
        center = (3, 3) if blocks else 5 if k == 2 else 6
    if isinstance(center, (tuple, list)):
        if len(center) != 2:
            raise RsmError(f"center must be an int or a pair (cube, axial), got {center!r}")
        return check_count(center[0], "center (cube)"), check_count(center[1], "center (axial)")
    center = check_count(center, "center")
    return (center, center) if blocks else (0, center)


def axial_distance(
    alpha: str | float | None,
    face: str,
    k: int,
    n_cube: int,
    n_runs: int,
    block_centers: tuple[int, int] | None,
) -> tuple[float, str]:
    """Axial distance (coded units) and its name for the given design sizes.

    ``n_cube`` is F (cube points), ``n_runs`` all runs of one replicate,
    ``block_centers`` the (cube, axial) block centre counts of a blocked design.

    >>> axial_distance("rotatable", "circumscribed", 5, 16, 32, None)
    (2.0, 'rotatable')
    >>> round(axial_distance("orthogonal", "circumscribed", 3, 8, 15, None)[0], 3)
    1.215
    """
    if face == "faced":
        if alpha not in (None, "face", 1, 1.0):
            raise RsmError(
                f"face='faced' fixes alpha at 1; drop alpha={alpha!r} or use "
                "face='circumscribed'"
            )
        return 1.0, "face"
    if alpha is None:
        alpha = "rotatable"
    if isinstance(alpha, numbers.Real) and not isinstance(alpha, bool):
        if not (math.isfinite(alpha) and alpha > 0):
            raise RsmError(f"alpha must be a positive number, got {alpha!r}")
        return float(alpha), "custom"
    name = str(alpha).strip().lower()
    if name == "rotatable":
        # sqrt of sqrt keeps perfect fourth powers exact: F = 4 -> sqrt(2), F = 16 -> 2.
        value = math.sqrt(math.sqrt(n_cube))
    elif name == "orthogonal":
        value = (n_cube * (math.sqrt(n_runs) - math.sqrt(n_cube)) ** 2 / 4.0) ** 0.25
    elif name == "orthogonal-blocks":
        if block_centers is None:
            raise RsmError("alpha='orthogonal-blocks' needs blocks=True (or use 'orthogonal')")
        n_c, n_a = block_centers
        value = math.sqrt(n_cube * (2 * k + n_a) / (2.0 * (n_cube + n_c)))
    elif name == "spherical":
        value = math.sqrt(k)
    elif name == "practical":
        value = k**0.25
    elif name == "face":
        value = 1.0
    else:
        raise RsmError(f"unknown alpha {alpha!r}; use one of {list(ALPHAS)} or a positive number")
    return value, name
