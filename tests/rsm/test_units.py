"""The one unit registry (rsm.units): SI prefixes by case, compound units, refusals."""

import pytest

from rsm.errors import RsmError
from rsm.units import parse, scale_from_si, to_si

PA = {"kg": 1, "m": -1, "s": -2}


@pytest.mark.parametrize(("unit", "si", "factor"), [
    # SI Brochure (BIPM, 9th ed. 2019), Table 7: m = milli = 1e-3, M = mega = 1e6
    ("mPa", "Pa", 1e-3),
    ("MPa", "Pa", 1e6),
    ("mm", "m", 1e-3),
    ("Mm", "m", 1e6),
    ("ms", "s", 1e-3),
    ("µs", "s", 1e-6),
    ("kN", "N", 1e3),
])
def test_prefixes_are_case_sensitive(unit, si, factor):
    assert to_si(unit) == (si, factor)


def test_another_case_is_read_only_when_unambiguous():
    # the old table lower-cased every unit, so "mPa" became MPa (1e6 instead of 1e-3)
    assert to_si("KPA") == ("Pa", 1e3) and to_si("MM") == ("m", 1e-3)
    with pytest.raises(RsmError, match="'MPA' is ambiguous.*MPa, mPa"):
        to_si("MPA")


def test_compound_units_from_their_definitions():
    # 1 cP = 1 mPa·s (CGS poise = 0.1 Pa·s, SI Brochure Table 9 footnote / NIST SP 811)
    assert parse("cP") == parse("mPa*s") == ({"kg": 1, "m": -1, "s": -1}, 1e-3)
    # 1 lbf = 0.45359237 kg × 9.80665 m/s² (NIST SP 811 B.8); 100 ft² = 9.290304 m²
    assert parse("lbf/100ft^2").factor == pytest.approx(4.4482216152605 / 9.290304, rel=1e-14)
    assert parse("lbf/100ft^2").exponents == PA
    assert parse("g/cm^3") == parse("g/cm3") == ({"kg": 1, "m": -3}, 1000.0)
    assert parse("Pa·s^n").exponents == {**PA, "s^n": 1}
    # "kg/m s" is ambiguous (SI Brochure §5.4.6: a solidus must not be followed by a product)
    assert parse("kg/m s") is None and parse("kg/(m*s)").exponents == {"kg": 1, "m": -1, "s": -1}


def test_scale_from_si_refuses_another_dimension():
    assert scale_from_si("ft/s", "m/s") == pytest.approx(1 / 0.3048, rel=1e-15)  # ft ≡ 0.3048 m
    assert scale_from_si("mm", "Pa") is None



def test_both_spellings_of_the_consistency_unit_are_one_unit():
    # issue 23: the tour wrote Pa.s^n in the design and Pa*s^n in the fit; every consumer
    # reads units through this registry, so all spellings must be the same unit
    from rsm.units import parse, scale_from_si

    spellings = ("Pa*s^n", "Pa.s^n", "Pa·s^n", "Pa s^n")
    assert len({str(parse(u)) for u in spellings}) == 1
    assert all(scale_from_si(u, "Pa*s^n") == 1.0 for u in spellings)
    assert scale_from_si("mPa.s^n", "Pa*s^n") == 1000.0
