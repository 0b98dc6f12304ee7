"""Box–Behnken designs against Box & Behnken (1960), Technometrics 2(4) 455–475,
and NIST/SEMATECH e-Handbook of Statistical Methods §5.3.3.6.2 (BBD for 3 factors)."""

import itertools
from collections import Counter

import numpy as np
import pytest

import rsm


def factors(k):
    return [rsm.Factor(f"x{i}", -1, 1) for i in range(k)]


def test_three_factor_bbd_is_the_published_15_run_design():
    # NIST 5.3.3.6.2 / Box & Behnken (1960): the 12 edge midpoints of the cube
    # (every pair at +-1 with the third factor at 0) plus 3 centre points.
    expected = Counter(
        tuple(float(v) for v in p)
        for p in itertools.product((-1, 0, 1), repeat=3) if sum(map(abs, p)) == 2
    )
    expected[(0.0, 0.0, 0.0)] = 3
    d = rsm.box_behnken(factors(3), seed=1)
    assert Counter(map(tuple, d.coded.tolist())) == expected
    assert d.n_runs == 15 and d.kind == "box-behnken" and d.center_points == (3,)


@pytest.mark.parametrize("k, runs", [(3, 15), (4, 27), (5, 46), (6, 54), (7, 62)])
def test_run_counts(k, runs):
    # Box & Behnken (1960) Table: 15, 27, 46, 54, 62 runs for 3..7 factors with
    # 3, 3, 6, 6, 6 centre points (6 and 7 factors: 48 and 56 BIBD points + 6).
    d = rsm.box_behnken(factors(k), randomize=False)
    assert d.n_runs == runs
    assert np.all(np.isin(d.coded, (-1.0, 0.0, 1.0)))


def test_seven_factor_design_is_the_balanced_incomplete_block_design():
    # Box & Behnken (1960): 7 blocks of 3 factors (each a 2^3), every pair of
    # factors together in exactly one block (a BIBD with lambda = 1).
    d = rsm.box_behnken(factors(7), randomize=False)
    supports = Counter(tuple(np.flatnonzero(r)) for r in d.coded if r.any())
    assert len(supports) == 7 and set(supports.values()) == {8}
    pairs = Counter(p for s in supports for p in itertools.combinations(s, 2))
    assert len(pairs) == 21 and set(pairs.values()) == {1}


def test_six_factor_design_has_six_blocks_of_three():
    d = rsm.box_behnken(factors(6), randomize=False)
    supports = Counter(tuple(np.flatnonzero(r)) for r in d.coded if r.any())
    assert len(supports) == 6 and all(len(s) == 3 for s in supports)
    # Each factor is varied in 3 of the 6 blocks, i.e. in 24 of the 48 points.
    assert (np.abs(d.coded) > 0).sum(axis=0).tolist() == [24] * 6


@pytest.mark.parametrize("k", [4, 7])
def test_four_and_seven_factor_designs_are_rotatable(k):
    # Box & Behnken (1960): the 4- and 7-factor designs are rotatable: the pure
    # fourth moment is three times the mixed one, [iiii] = 3 [iijj].
    x = rsm.box_behnken(factors(k), randomize=False).coded
    assert np.sum(x[:, 0] ** 4) == 3 * np.sum(x[:, 0] ** 2 * x[:, 1] ** 2)


def test_standard_order_first_factor_fastest_centres_last():
    d = rsm.box_behnken(factors(3), randomize=False)
    assert d.coded[:4].tolist() == [[-1, -1, 0], [1, -1, 0], [-1, 1, 0], [1, 1, 0]]
    assert d.coded[4:8].tolist() == [[-1, 0, -1], [1, 0, -1], [-1, 0, 1], [1, 0, 1]]
    assert not d.coded[-3:].any()


@pytest.mark.parametrize("k, n_blocks, size", [(4, 3, 9), (5, 2, 23)])
def test_blocked_variants_are_orthogonally_blocked(k, n_blocks, size):
    # Box & Behnken (1960): 4 factors in 3 blocks of 9, 5 factors in 2 blocks of 23.
    d = rsm.box_behnken(factors(k), blocks=True, seed=3)
    assert d.n_blocks == n_blocks and Counter(d.block.tolist()) == dict.fromkeys(
        range(1, n_blocks + 1), size
    )
    # Orthogonal blocking: within each block the first moments and cross products
    # vanish and every factor's sum of squares is the same share of the block.
    for b in range(1, n_blocks + 1):
        x = d.coded[d.block == b]
        assert np.all(x.sum(axis=0) == 0)
        assert np.all((x.T @ x)[~np.eye(k, dtype=bool)] == 0)
        assert len(set((x**2).sum(axis=0).tolist())) == 1
    assert sorted(map(tuple, d.coded.tolist())) == sorted(
        map(tuple, rsm.box_behnken(factors(k), randomize=False).coded.tolist())
    )


def test_blocked_centre_points_per_block():
    d = rsm.box_behnken(factors(4), blocks=True, center=2, randomize=False)
    assert d.center_points == (2, 2, 2) and d.n_runs == 24 + 6


def test_randomisation_is_within_blocks_and_reproducible():
    a = rsm.box_behnken(factors(4), blocks=True, seed=11)
    b = rsm.box_behnken(factors(4), blocks=True, seed=11)
    assert a == b
    assert sorted(a.run_order[a.block == 2].tolist()) == list(range(10, 19))
    assert not np.array_equal(a.run_order, rsm.box_behnken(factors(4), blocks=True,
                                                           seed=12).run_order)


@pytest.mark.parametrize(
    "k, kwargs, message",
    [(2, {}, "3 to 7 factors"), (8, {}, "3 to 7 factors"), (3, {"blocks": True}, "4 and 5"),
     (3, {"center": -1}, "at least 0")],
)
def test_bad_input(k, kwargs, message):
    with pytest.raises(rsm.RsmError, match=message):
        rsm.box_behnken(factors(k), **kwargs)
