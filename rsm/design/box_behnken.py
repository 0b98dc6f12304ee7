"""Box–Behnken designs for 3 to 7 factors, with the blocked variants for 4 and 5 factors.

The points are pydoe's :func:`pydoe.bbdesign`: for 3–5 factors every pair of
factors carries a 2^2 factorial with the others at their centre; for 6 and 7
factors the (partially) balanced incomplete-block designs of Box & Behnken
(1960) with a 2^3 factorial in each block of three factors (48 and 56 points,
54 and 62 runs with 6 centre points). Here they are put in standard order
(first factor fastest inside each building block, centre points last) and
optionally grouped into the orthogonal blocks of Box & Behnken (1960):
4 factors in 3 blocks of 9 runs, 5 factors in 2 blocks of 23 runs.

Examples
--------
>>> from rsm import Factor
>>> d = box_behnken([Factor(n, -1, 1) for n in "ABC"], randomize=False)
>>> d.n_runs, d.center_points
(15, (3,))
>>> d.coded[:4].tolist()
[[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [1.0, 1.0, 0.0]]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pydoe

from rsm.design.design import Design, build, check_count, yates_sorted
from rsm.errors import RsmError
from rsm.factors import Factor, check_factors

#: Centre points of the published designs (Box & Behnken 1960, Table 1 / NIST 5.3.3.6.2):
#: 15, 27, 46, 54, 62 runs for 3..7 factors.
DEFAULT_CENTERS = {3: 3, 4: 3, 5: 6, 6: 6, 7: 6}

#: Orthogonal blocking (Box & Behnken 1960): the factor pairs making up each block.
#: 4 factors: the three perfect matchings of the pairs; 5 factors: two complementary 5-cycles,
#: so in every block each factor is varied in the same number of runs.
BLOCK_PAIRS = {
    4: (((0, 1), (2, 3)), ((0, 2), (1, 3)), ((0, 3), (1, 2))),
    5: (
        ((0, 1), (1, 2), (2, 3), (3, 4), (0, 4)),
        ((0, 2), (0, 3), (1, 3), (1, 4), (2, 4)),
    ),
}


def box_behnken(
    factors: Sequence[Factor],
    center: int | None = None,
    blocks: bool = False,
    randomize: bool = True,
    seed: int | None = None,
) -> Design:
    """Box–Behnken design for 3–7 factors.

    Parameters
    ----------
    factors:
        3 to 7 factors; points use the coded levels -1, 0, +1 (low, centre, high).
    center:
        Centre points: the total for an unblocked design, per block when ``blocks``.
        Default: the published designs' 3 (3–4 factors) or 6 (5–7 factors) in total;
        blocked: 1 per block for 4 factors (27 runs), 3 per block for 5 factors (46 runs).
    blocks:
        Use the orthogonally blocked arrangement (4 factors: 3 blocks; 5 factors: 2 blocks).
    randomize, seed:
        Randomise the run order within blocks, reproducibly from ``seed``.

    Examples
    --------
    >>> from rsm import Factor
    >>> d = box_behnken([Factor(n, -1, 1) for n in "ABCDE"], blocks=True, seed=1)
    >>> d.n_runs, d.n_blocks, d.center_points
    (46, 2, (3, 3))
    """
    factors = check_factors(factors)
    k = len(factors)
    if k not in DEFAULT_CENTERS:
        raise RsmError(
            f"a Box–Behnken design needs 3 to 7 factors, got {k}; use central_composite() "
            "or optimal_design() for other factor counts"
        )
    points = pydoe.bbdesign(k, center=0)
    groups = _building_blocks(points)
    if blocks:
        if k not in BLOCK_PAIRS:
            raise RsmError(
                f"blocked Box–Behnken designs exist for 4 and 5 factors, not {k}; "
                "set blocks=False"
            )
        per_block = DEFAULT_CENTERS[k] // len(BLOCK_PAIRS[k]) if center is None else center
        per_block = check_count(per_block, "center")
        parts, labels = [], []
        for b, pairs in enumerate(BLOCK_PAIRS[k], start=1):
            rows = [groups[pair] for pair in pairs] + [np.zeros((per_block, k))]
            parts.extend(rows)
            labels.extend([b] * sum(len(r) for r in rows))
        coded, block = np.vstack(parts), labels
        centers = (per_block,) * len(BLOCK_PAIRS[k])
    else:
        n_center = check_count(DEFAULT_CENTERS[k] if center is None else center, "center")
        coded = np.vstack([*groups.values(), np.zeros((n_center, k))])
        block, centers = None, (n_center,)
    return build(factors, coded, block, "box-behnken", randomize, seed, center_points=centers)


def _building_blocks(points: np.ndarray) -> dict[tuple[int, ...], np.ndarray]:
    """Group pydoe's points by the factors they vary, each group in Yates order."""
    groups: dict[tuple[int, ...], list[np.ndarray]] = {}
    for row in points:
        groups.setdefault(tuple(np.flatnonzero(row)), []).append(row)
    return {support: yates_sorted(np.array(rows)) for support, rows in groups.items()}
