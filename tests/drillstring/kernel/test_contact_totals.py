"""Contact totals per output interval, accumulated at the integrator's steps.

The pulse of the reference file (spec §7.1: 0.1–0.2 s) throws the FixedDamping string onto the
wall at elements 9–11 around t = 0.17–0.22 s (spec §10.3 plots element 11's contact).
"""

from __future__ import annotations

import numpy as np
import pytest

from drillstring import presets, simulate
from drillstring.kernel.contact import contact_interval
from drillstring.layout import N_SLOTS, W_CMAG, W_PEN

KEYS = ("contact_count", "contact_duration", "contact_impulse", "contact_peak")


def test_a_contact_opening_within_a_step_counts_for_the_part_it_lasts():
    wk = np.zeros((2, N_SLOTS, 3))
    pen0 = np.array([-1.0, 2.0, 0.0, 5.0])   # e1 A out, e1 B in, e2 A out, e2 B in
    mag0 = np.array([0.0, 2.0, 0.0, 5.0])
    wk[0, W_PEN, :2] = (3.0, -2.0)             # e1 A enters at 1/4 of the step, B leaves at 1/2
    wk[0, W_CMAG, :2] = (3.0, 0.0)
    wk[1, W_PEN, :2] = (-4.0, 7.0)             # e2 A stays out, e2 B stays in
    wk[1, W_CMAG, :2] = (0.0, 7.0)
    acc = np.zeros(4)
    contact_interval(wk, pen0, mag0, 0.01, acc)
    # linear penetration: e1 A 0.0075 s (impulse ½·0.0075·3), e1 B 0.005 s (½·0.005·2),
    # e2 B the whole step (trapezoid ½·0.01·(5 + 7))
    assert acc[1] == pytest.approx(0.0075 + 0.005 + 0.01)
    assert acc[0] == pytest.approx(0.5 * 0.0075 * 3 + 0.5 * 0.005 * 2 + 0.5 * 0.01 * 12)
    assert acc[2] == 1.0 and acc[3] == 7.0
    assert pen0.tolist() == [3.0, -2.0, -4.0, 7.0] and mag0.tolist() == [3.0, 0.0, 0.0, 7.0]


@pytest.fixture(scope="module")
def fd():
    return presets.reference_2022(damping=10000.0, drag=None, buoyancy=False, fluid="constant")


def test_contact_metrics_do_not_depend_on_the_output_rate(fd):
    coarse = simulate(fd, t_end=0.4, output_rate=50.0)
    fine = simulate(fd, t_end=0.4, output_rate=1000.0)
    m_coarse, m_fine = coarse.metrics(), fine.metrics()
    assert m_fine["contact_count"] >= 4 and m_fine["contact_impulse"] > 100.0
    for key in KEYS:
        assert m_coarse[key] == pytest.approx(m_fine[key], rel=1e-9), key
    # the totals of the intervals add up: impulse per interval summed = the metric
    assert fine["contact_impulse"].sum() == pytest.approx(m_fine["contact_impulse"])
    assert fine.units["contact_impulse"] == "N·s" and fine.units["contact_onsets"] == "1"
    # at 1 kHz the sampled forces (the previous estimate) agree with the step totals
    sampled_time = sum(float((fine[c] > 0).sum()) * 1e-3 for c in fine.signals.columns
                       if c.startswith("contact_force_e") and c.count("_") == 3)
    assert sampled_time == pytest.approx(m_fine["contact_duration"], rel=0.05)


def test_scipy_bdf_totals_come_from_the_samples_and_agree(fd):
    ref = simulate(fd, t_end=0.4, output_rate=1000.0).metrics()
    bdf = simulate(fd, t_end=0.4, output_rate=1000.0, method="bdf").metrics()
    assert bdf["contact_duration"] == pytest.approx(ref["contact_duration"], rel=0.02)
    assert bdf["contact_impulse"] == pytest.approx(ref["contact_impulse"], rel=0.02)
    assert bdf["contact_peak"] == pytest.approx(ref["contact_peak"], rel=0.02)


def test_metrics_after_a_time_keep_only_the_intervals_after_it(fd):
    res = simulate(fd, t_end=0.4, output_rate=100.0)
    assert res.metrics(after=0.3)["contact_impulse"] == 0.0
    early = res.metrics(after=0.15)["contact_impulse"]
    assert early == pytest.approx(res.metrics()["contact_impulse"], rel=1e-12)
