"""Two-level factorials: Yates order, generators, resolution and alias chains.

Sources: Montgomery, Design and Analysis of Experiments (DAE) §6.3 (standard order
(1), a, b, ab, c, ac, bc, abc), §8.2 (2^(5-1) with E = ABCD, resolution V) and
Table 8.14; NIST/SEMATECH e-Handbook §5.3.3.4.7 ("Summary tables of useful
fractional factorial designs": 6 factors resolution IV in 16 runs, 7 factors
resolution III in 8 runs, 8 factors resolution V in 64 runs). pydoe's
fracfact/fracfact_aliasing is the independent implementation cross-checked.
"""

from collections import Counter

import numpy as np
import pydoe
import pytest

import rsm
from rsm.design.factorial import resolve_fraction
from rsm.design.generators import alias_list, resolution


def factors(names):
    return [rsm.Factor(n, -1, 1) for n in names]


def test_full_2_cubed_in_yates_standard_order():
    # Montgomery DAE 6.3: (1), a, b, ab, c, ac, bc, abc.
    d = rsm.factorial(factors("ABC"), randomize=False)
    assert d.coded.tolist() == [
        [-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1],
        [-1, -1, 1], [1, -1, 1], [-1, 1, 1], [1, 1, 1],
    ]
    assert d.generators is None and d.resolution is None and d.aliases == []


def test_half_fraction_of_five_factors_is_resolution_v():
    # Montgomery DAE 8.2: 2^(5-1)_V with E = ABCD, I = ABCDE.
    d = rsm.factorial(factors("ABCDE"), fraction="E=A*B*C*D", randomize=False)
    assert d.n_runs == 16 and d.resolution == 5
    assert np.all(np.prod(d.coded, axis=1) == 1)  # every run satisfies I = ABCDE
    assert d.aliases[0] == "A = B*C*D*E" and "A*B = C*D*E" in d.aliases


@pytest.mark.parametrize(
    "k, res, runs", [(5, "V", 16), (6, "IV", 16), (7, "III", 8), (8, "V", 64), (6, 5, 32)]
)
def test_smallest_fraction_of_a_resolution_nist_table(k, res, runs):
    names = tuple(f"x{i}" for i in range(k))
    d = rsm.factorial(factors(names), fraction=res, randomize=False)
    assert d.n_runs == runs  # NIST 5.3.3.4.7 summary table
    expected = {"III": 3, "IV": 4, "V": 5}.get(res, res)
    assert d.resolution >= expected
    # Orthogonal columns: a regular fraction is an orthogonal array of strength res - 1.
    assert np.array_equal(d.coded.T @ d.coded, runs * np.eye(k))


def _groups(chains):
    def norm(effect):
        return frozenset(effect.lstrip("-").lower().replace("*", ""))

    return {frozenset(norm(e) for e in chain.split(" = ")) for chain in chains}


@pytest.mark.parametrize("words", ["a b c ab ac", "a b c d abcd", "a b c abc bc"])
def test_aliases_agree_with_pydoe(words):
    names = tuple("ABCDE")
    ours = rsm.factorial(factors(names), fraction=words, randomize=False)
    theirs = pydoe.fracfact(words)
    assert Counter(map(tuple, ours.coded.tolist())) == Counter(map(tuple, theirs.tolist()))
    their_map, _ = pydoe.fracfact_aliasing(theirs)
    their_groups = {frozenset(frozenset(e) for e in g.split(" = ")) for g in their_map}
    assert _groups(ours.aliases) <= their_groups


def test_negative_generator_signs():
    # E = -AC: I = -ACE, so A is aliased with -CE.
    d = rsm.factorial(factors("ABCDE"), fraction="D=A*B, E=-A*C", randomize=False)
    assert d.resolution == 3
    assert "A = B*D = -C*E = -A*B*C*D*E" in d.aliases
    assert np.all(d.coded[:, 4] == -d.coded[:, 0] * d.coded[:, 2])


def test_generator_forms_agree():
    names = ("dmin", "tau", "kappa", "rho", "v")
    assert resolve_fraction("a b c d abcd", names) == "v=dmin*tau*kappa*rho"
    assert resolve_fraction("v = dmin*tau*kappa*rho", names) == "v=dmin*tau*kappa*rho"
    assert resolution("v=dmin*tau*kappa*rho", names) == 5
    assert alias_list("v=dmin*tau*kappa*rho", names)[0] == "dmin = tau*kappa*rho*v"


def test_multilevel_full_factorial_and_centres():
    d = rsm.factorial(factors("AB"), levels=3, randomize=False)
    assert d.n_runs == 9 and d.coded[:3].tolist() == [[-1, -1], [0, -1], [1, -1]]
    c = rsm.factorial(factors("AB"), center=3, replicates=2, randomize=False)
    assert c.n_runs == 2 * (4 + 3) and c.center_points == (6,)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"fraction": "C=A*Z"}, "not a factor"),
        ({"fraction": "C=A"}, "two or more"),
        ({"fraction": "C=A*B, D=A*C"}, "generated factor"),
        ({"fraction": "a b"}, "words"),
        ({"fraction": "a b c ae"}, "not a base factor"),
        ({"fraction": 2}, "III or higher"),
        ({"levels": 3, "fraction": "IV"}, "two-level"),
        ({"levels": 1}, "at least 2"),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(rsm.RsmError, match=message):
        rsm.factorial(factors("ABCD"), **kwargs)
