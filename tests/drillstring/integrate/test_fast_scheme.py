"""The fixed-step fast scheme's step control: start-up and pulse windows, contact splits.

Spec §12-12: gravity, the speed step (t = 0) and the force pulse (0.1–0.2 s) all act on the
string at rest at once; the fast scheme resolves that start-up at h / 4 (integrate.py).
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from drillstring import presets, simulate
from drillstring.build import build_model
from drillstring.config import Pulse
from drillstring.integrate import FAST_REFINE, fine_windows, integrate


def test_windows_cover_the_start_up_and_the_pulse_on_whole_steps():
    cfg = presets.reference_2022()
    assert fine_windows(build_model(cfg, 30.0), 0.004, 30.0).tolist() == [[0.0, 0.1], [0.1, 0.2]]
    late = replace(cfg, pulse=Pulse(element=10, start=5.0, stop=5.1))
    w = fine_windows(build_model(late, 30.0), 0.0045, 30.0)
    assert w[0].tolist() == pytest.approx([0.0, 23 * 0.0045])            # 0.1 s up to whole steps
    assert w[1].tolist() == pytest.approx([1111 * 0.0045, 1134 * 0.0045])  # 5.0–5.1 s, widened
    off = replace(cfg, pulse=Pulse(element=0))
    assert fine_windows(build_model(off, 30.0), 0.004, 30.0).tolist() == [[0.0, 0.1]]


def test_fine_steps_are_taken_and_land_on_the_window_ends():
    cfg = replace(presets.reference_2022(damping=10000.0, drag=None, buoyancy=False,
                                         fluid="constant"), pulse=Pulse(element=0))
    km = build_model(cfg, 0.3)
    sol = integrate(km, 0.3, method="rosw-fixed", output_rate=1000.0)
    # [0, 0.1) at 1 ms, then 4 ms steps: 100 + 50 (no pulse, so no contact to split)
    assert sol.stats["steps"] == 100 + 50 and sol.stats["contact_steps_split"] == 0
    plain = integrate(km, 0.3, method="rosw-fixed", output_rate=1000.0, refine=1)
    assert plain.stats["steps"] == 75
    assert FAST_REFINE == 4


def test_pulse_contacts_are_split_and_follow_the_reference():
    # FixedDamping with the file's pulse hits the wall at elements 9-11 around 0.17-0.22 s
    cfg = presets.reference_2022(damping=10000.0, drag=None, buoyancy=False, fluid="constant")
    ref = simulate(cfg, t_end=0.4).metrics()
    fast = simulate(cfg, t_end=0.4, method="rosw-fixed")
    assert fast.stats["contact_steps_split"] >= 1
    m = fast.metrics()
    assert m["contact_count"] == ref["contact_count"]
    for key in ("contact_duration", "contact_impulse", "contact_peak"):
        assert m[key] == pytest.approx(ref[key], rel=0.01), key


def test_contact_rich_fast_runs_warn():
    # FixedDamping at 120 rpm touches the wall ~4 times a second after the start-up; over
    # 30 s the fast scheme's metrics are then 10.6 % off the reference (simulate.py)
    import warnings

    from drillstring.config import apply_overrides
    from drillstring.errors import AccuracyWarning

    cfg = apply_overrides(presets.reference_2022(damping=1e4, drag=None, buoyancy=False,
                                                 fluid="constant"), {"rpm": 120.0})
    with pytest.warns(AccuracyWarning, match="contact onsets per simulated second"):
        simulate(cfg, t_end=4.0, method="rosw-fixed")
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        simulate(cfg, t_end=4.0)                      # the error-controlled method: no warning
        simulate(presets.reference_2022(), t_end=4.0, method="rosw-fixed")  # few contacts
