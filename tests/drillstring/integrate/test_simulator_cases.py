"""The reference cases of the 20-sim files: DampingModel and FixedDamping, 30 s and 100 s.

Reference: ../shared/reference/drillstring-reference-model.md ("spec") §9, §10, §13.
Each case also writes the file's three plots (joint-13 bending moment, hook load,
element-11 contact, spec §10.3).
"""

from __future__ import annotations

import numpy as np
import pytest

from drillstring import presets, simulate
from drillstring.fluid import resolve_model

PLOTS = ("bending_moment_j13_x", "hook_load", "contact_force_e11_a_x")
M, G, V = 196.8, 9.8066, 0.0252
#: hook load / Σ(element loads) of the axial chain with the file's supports (spec §13.2-1)
HOOK_SHARE = 36145.6 / (22 * M * G)
C_C = 2 * np.sqrt(M / 2.37e-7)


@pytest.fixture(scope="module")
def dm30():
    """DampingModel (Eq. 6, Eq. 7, buoyancy) with τ = 5 Pa, κ = 1, ρ = 1000 kg/m³, v = 0.75 m/s."""
    return simulate(presets.reference_2022(fluid="constant"), t_end=30.0)


@pytest.fixture(scope="module")
def fd30():
    """FixedDamping (R = 1e4 N·s/m, no buoyancy, no drag) with the same constant inputs."""
    cfg = presets.reference_2022(damping=10000.0, drag=None, buoyancy=False, fluid="constant")
    return simulate(cfg, t_end=30.0)


def test_fixed_damping_30s(fd30, tmp_path):
    assert fd30.t[-1] == pytest.approx(30.0)
    m = fd30.metrics(after=10.0)
    # on average the supports carry the weight: hook + WOB = Σ m g = 42,458.66 N (spec §13.2-1)
    assert m["hook_load_mean"] + m["wob_mean"] == pytest.approx(22 * M * G, rel=1e-4)
    # spec §13.2-1: "FD's steady value should approach 36.1 kN (ignoring contact effects)";
    # the unbalance whirl bends the string, which shortens it and lifts it off the bottom
    # spring by ~0.3 mm: +0.9 % here (without the unbalance the static 36,145.6 N returns)
    assert m["hook_load_mean"] == pytest.approx(36145.6, rel=0.015)
    assert np.all(fd30["damping_e13"] == 10000.0) and np.all(fd30["drag_e5"] == 0.0)
    # spec §13.2-2: the ideal speed source holds 10 rad/s whatever the string does
    assert np.all(np.abs(fd30["top_speed"][fd30.t > 1.2] - 10.0) < 1e-3)
    fd30.plot(PLOTS, path=tmp_path / "fd30.png")
    assert (tmp_path / "fd30.png").stat().st_size > 1000


def test_damping_model_30s(dm30, tmp_path):
    m = dm30.metrics(after=10.0)
    late = dm30.t >= 10.0
    drag = np.mean([dm30[f"drag_e{e}"][late].mean() for e in range(1, 23)])
    # spec §8.4: Eq. 7 at (τ, κ, ρ, v) = (5, 1, 1000, 0.75) with d_min ≈ 0.03646 fed in metres
    x = {"dmin": 0.03646, "tau": 5.0, "kappa": 1.0, "rho": 1000.0, "v": 0.75}
    assert drag == pytest.approx(resolve_model("eq7").predict(x)[0], rel=5e-3)
    # on average hook + WOB = Σ(m g − U − F_a) (buoyancy U = V ρ g, drag upward; spec §8.4)
    loads = 22 * (M * G - V * 1000.0 * G - drag)
    assert m["hook_load_mean"] + m["wob_mean"] == pytest.approx(loads, rel=1e-4)
    # spec §13.2-1: hook ≈ 0.85131·Σ loads (+0.9 % whirl shortening, see the FD test)
    assert m["hook_load_mean"] == pytest.approx(HOOK_SHARE * loads, rel=0.015)
    # spec §8.3: R_x = ζ(d_min,x in metres, τ, κ, ρ, v)/100·C_c at every step (Eq. 6)
    zeta = resolve_model("eq6")
    d = dm30["dmin_e13"][::50]
    x = {"dmin": d, "tau": 5.0, "kappa": 1.0, "rho": 1000.0, "v": 0.75}
    np.testing.assert_allclose(dm30["damping_e13"][::50], zeta.predict(x) / 100 * C_C,
                               rtol=1e-12)
    dm30.plot(PLOTS, path=tmp_path / "dm30.png")
    assert (tmp_path / "dm30.png").stat().st_size > 1000


def test_cases_differ_in_the_fluid_forces_only(dm30, fd30):
    # spec §9: the two files differ in S_z (buoyancy, drag) and R_x, R_y only: the top drive
    # is identical and the mean hook load drops by 0.85·Σ(U + F_a)
    np.testing.assert_allclose(dm30["top_speed"], fd30["top_speed"], rtol=1e-9)
    drop = fd30.metrics(after=10)["hook_load_mean"] - dm30.metrics(after=10)["hook_load_mean"]
    drag = resolve_model("eq7").predict({"dmin": 0.03646, "tau": 5.0, "kappa": 1.0,
                                         "rho": 1000.0, "v": 0.75})[0]
    assert drop == pytest.approx(HOOK_SHARE * 22 * (V * 1000 * G + drag), rel=0.02)


#: case-study statistics compared between the fast scheme and the reference
FAST_METRICS = ("hook_load_mean", "hook_load_std", "wob_mean", "wob_std", "bending_moment_j5_std",
                "bending_moment_j10_std", "bending_moment_j10_p2p", "bending_moment_j13_std",
                "bending_moment_j13_p2p", "bending_moment_j20_std")


@pytest.fixture(scope="module")
def dm30_noise():
    """DampingModel with the reference's seeded |interpolated uniform noise| inputs (§8.1)."""
    return simulate(presets.reference_2022(), t_end=30.0)


CASE_CONFIGS = {
    "dm30": lambda: presets.reference_2022(fluid="constant"),
    "fd30": lambda: presets.reference_2022(damping=10000.0, drag=None, buoyancy=False,
                                           fluid="constant"),
    "dm30_noise": presets.reference_2022,
}


@pytest.mark.parametrize("case", list(CASE_CONFIGS))
def test_fast_scheme_reproduces_the_case_study_metrics(case, request):
    # the fixed-step fast scheme (default step) against the error-controlled reference over
    # 30 s: every case-study metric within 2 % (the acceptance bound). With constant
    # inputs the contacts have died out after 5 s (count and impulse 0 in both), so there
    # the check rests on the hook-load, WOB and bending-moment statistics, which must be
    # non-zero for the comparison to mean anything; the random inputs keep 4 contacts
    ref = request.getfixturevalue(case)
    fast = simulate(CASE_CONFIGS[case](), t_end=30.0, method="rosw-fixed")
    ref_m, fast_m = ref.metrics(after=5.0), fast.metrics(after=5.0)
    for key in FAST_METRICS:
        assert ref_m[key] > 0.0, key
        assert fast_m[key] == pytest.approx(ref_m[key], rel=0.02), key
    assert fast_m["contact_count"] == ref_m["contact_count"]
    assert (ref_m["contact_count"] > 0) == (case == "dm30_noise")
    for key in ("contact_impulse", "contact_duration", "contact_peak"):
        assert fast_m[key] == pytest.approx(ref_m[key], rel=0.02, abs=1e-9), key


@pytest.mark.slow
def test_damping_model_100s_with_the_reference_random_inputs(tmp_path):
    # spec §10.1: 0–100 s; spec §8.1: |interpolated uniform noise| inputs (seeded here)
    res = simulate(presets.reference_2022(), t_end=100.0)
    assert res.t[-1] == pytest.approx(100.0)
    for name, amp in (("tau", 10.0), ("kappa", 2.0), ("rho", 1500.0), ("v", 1.5)):
        x = res[name]
        assert x.min() >= 0.0 and x.max() <= amp
    # spec §13.2-8: R stays within about [3.6k, 16.3k] N·s/m for admissible inputs
    r = res["damping_e13"]
    assert 3000.0 < r.min() and r.max() < 17000.0
    # spec §12-5: Eq. 7's pole lies inside the random input box; without a guard (the file)
    # the drag spikes but the run completes, and every signal stays finite
    assert np.isfinite(res.signals.to_numpy()).all()
    res.plot(PLOTS, path=tmp_path / "dm100.png")
    assert (tmp_path / "dm100.png").stat().st_size > 1000
