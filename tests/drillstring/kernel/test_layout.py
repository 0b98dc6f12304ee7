"""The kernel's one layout table and the model/data split (drillstring/layout.py).

Reference: drillstring/docs/reference-model.md §State (402 states for 22 elements) and
§Signals; the MuJoCo model/data split of the architecture (Model written once, Data the
only thing the kernel writes).
"""

from __future__ import annotations

import numpy as np
import pytest

from drillstring import SimulationError, presets
from drillstring import layout as L
from drillstring.build import build_model
from drillstring.kernel.rhs import rhs


def test_tables_generate_contiguous_offsets():
    for table, offsets in ((L.PARAMETERS, (L.P_N, L.P_AMPLITUDE)),
                           (L.ELEMENT_PARAMETERS, (L.EP_M, L.EP_FREQUENCY)),
                           (L.JOINT_PARAMETERS, (L.JP_KS, L.JP_RT)),
                           (L.QUANTITIES, (L.Q_DMIN, L.Q_PLASTIC)),
                           (L.MODEL_PARAMETERS, (L.M_TRANSFORM, L.M_HIGH)),
                           (L.SLOTS, (L.W_A, L.W_INERTIA)),
                           (L.COUNTERS, (L.ST_T, L.ST_EVENTS))):
        first, last = offsets
        assert L.starts(table)[0] == first == 0
        assert L.starts(table)[-1] == last == L.width(table) - table[-1].width
    # the file's 22-element string: 402 states (9 per element, 6 per joint, 3 for the
    # angular momentum of elements 2..22, 6 PID, 6 unbalance, 3 bottom)
    lay, names = L.build_layout(22, 10)
    assert len(names) == 22 * 9 + 21 * 6 + 21 * 3 + 6 + 6 + 3 == 402
    assert names[lay[L.LAY_EO + 12] + L.E_DISPLACEMENT] == "displacement_e13_x"
    assert names[lay[L.LAY_EO + 22 + 12] + 2] == "angular_momentum_e13_z"
    assert names[lay[L.LAY_EO + 44 + 4] + L.J_ROTATION + 1] == "joint_rotation_j5_y"
    assert names[lay[L.LAY_PID] + L.PID_PI] == "pid_pi_x"
    assert names[lay[L.LAY_UNB] + L.U_MOMENTUM + 2] == "unbalance_momentum_z"
    assert names[lay[L.LAY_BOT]] == "bottom_spring_x"


def test_signal_offsets_names_and_units_come_from_one_table():
    n = 22
    names = L.signal_names(n)
    assert len(names) == L.N_FIXED_SIGNALS + L.PER_JOINT * (n - 1) + L.PER_ELEMENT * n == 517
    assert names[L.S_TOP_ANGLE] == "top_angle" and names[L.S_HOOK] == "hook_load"
    j13 = L.N_FIXED_SIGNALS + L.PER_JOINT * 12
    assert names[j13 + L.SJ_MAGNITUDE] == "bending_moment_j13"
    e11 = L.N_FIXED_SIGNALS + L.PER_JOINT * (n - 1) + L.PER_ELEMENT * 10
    assert names[e11 + L.SE_CONTACT + L.SC_COMPONENTS] == "contact_force_e11_a_x"
    assert names[e11 + L.SE_CONTACT + L.PER_END + L.SC_MAGNITUDE] == "contact_force_e11_b"
    assert names[e11 + L.SE_FLUID + L.D_DAMPING_Y] == "damping_e11_y"
    assert names[e11 + L.SE_POSITION + 2] == "position_e11_z"
    assert names[e11 + L.SE_ANGLE] == "angle_e11_x"
    # every signal has an SI unit, and metrics named after a signal share it
    units = {name: L.unit_of(name) for name in (*names, *L.CONTACT_TOTAL_NAMES)}
    assert units["damping_e11_y"] == "N·s/m" and units["contact_impulse"] == "N·s"
    assert names[e11 + L.SE_FLUID + L.D_ADDED_MASS] == "added_mass_e11"
    assert units["added_mass_e11"] == "kg"
    assert L.unit_of("bending_moment_j13_p2p") == "N·m"
    with pytest.raises(SimulationError, match="no signal 'torque'"):
        L.unit_of("torque")


def test_the_kernel_writes_data_never_the_model():
    km = build_model(presets.reference_2022(), 1.0)
    arrays = list(km.model)
    before = [a.copy() for a in arrays]
    assert not any(a.flags.writeable for a in arrays)
    data = km.data(signals=True)
    y = np.random.default_rng(3).normal(0.0, 1e-3, km.n_states)
    dy = np.empty(km.n_states)
    rhs(0.25, y, dy, km.model, data)
    for a, b in zip(before, arrays):
        np.testing.assert_array_equal(a, b)
    assert np.all(np.isfinite(data.sig)) and np.any(data.wk != 0.0)
    # a writing kernel would not even compile against the read-only arrays
    with pytest.raises(ValueError, match="read-only"):
        km.model.elem[0, L.EP_M] = 1.0
