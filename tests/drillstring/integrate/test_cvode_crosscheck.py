"""The compiled Rosenbrock-W reference against an independent integrator: SUNDIALS CVODE.

CVODE (Hindmarsh et al., ACM TOMS 31 (2005) 363-396; BDF orders 1-5, through
scikit-sundae, a test extra) integrates the same compiled right-hand side
(``bench/cvode_peer.py``, the benchmark's peer). Over the first second of the reference
DampingModel run (start-up, the force pulse at 0.1-0.2 s and the wall contacts it
causes) both, at rtol = atol = 1e-7, must give the same signals to well within that
tolerance: measured, the largest difference is ≤ 1e-6 of each signal's range (hook load
0.035 N of 35.7 kN) and both see the same 4 contact onsets.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from drillstring import presets, simulate

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def peer():
    spec = importlib.util.spec_from_file_location("cvode_peer", ROOT / "bench" / "cvode_peer.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["cvode_peer"] = module
    spec.loader.exec_module(module)
    return module


def test_cvode_and_rosw_agree_over_the_reference_start_up(peer):
    cfg = presets.reference_2022(fluid="constant")
    ours = simulate(cfg, t_end=1.0, rtol=1e-7)
    cvode = peer.cvode_result(cfg, 1.0, rtol=1e-7)
    assert cvode.t.size == ours.t.size and np.array_equal(cvode.t, ours.t)
    for name in ("hook_load", "wob", "top_speed", "bending_moment_j13_x",
                 "contact_force_e11_a_x", "position_e11_x"):
        a, b = ours[name], cvode[name]
        assert np.max(np.abs(a - b)) <= 1e-5 * np.ptp(a), name
    onsets = ours.signals["contact_onsets"].sum()
    assert onsets == cvode.signals["contact_onsets"].sum() == 4


def test_cvode_root_finding_locates_the_contacts_the_samples_show(peer):
    cfg = presets.reference_2022(fluid="constant")
    res = peer.cvode_result(cfg, 1.0, rtol=1e-7, roots=True)
    # the pulse presses four end points (elements 9-11) into the wall: each onset and each
    # release located, and the same 4 onsets the samples show
    assert res.stats["contact_onsets_located"] == res.stats["contact_releases_located"] == 4
    assert res.signals["contact_onsets"].sum() == 4
