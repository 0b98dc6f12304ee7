"""The unit run: forcing iterated to the unit's wet frequency (drillstring.cfd.resonance).

Without OpenFOAM, the sub-cases are "run" by writing the force history of the exact linear
theory (Chen et al. 1976) for the case's own frequency and amplitude into the file OpenFOAM
would write; the iteration must then land on the strip model of the exact theory
(drillstring.cfd.unit), whose numbers are the reference. With OpenFOAM (marker
``openfoam``), one concentric Newtonian unit at the campaign's numerics.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from drillstring.cfd.case import FORCE_FILE, Numerics, read_record
from drillstring.cfd.resonance import (
    MAX_ITERATIONS,
    RESONANCE_RTOL,
    UnitSpec,
    impulse_peak,
    read_unit,
    run_unit,
)
from drillstring.cfd.runner import STATUS_FILE
from drillstring.cfd.theory import annulus_force_coefficient

RHO, NU = 1000.0, 1e-4


def _theory_runner(calls: list[str]):
    """A run_case that writes the exact force history of the case (concentric, Newtonian)."""

    def run(folder: Path, timeout_s=None):
        calls.append(folder.name)
        rec = read_record(folder)
        a, b = rec["section"]["outer_radius_m"], rec["section"]["wellbore_radius_m"]
        omega, amp = rec["motion"]["omega_rad_s"], rec["motion"]["amplitude_m"]
        nu = rec["factors"]["kappa_pa_sn"] / rec["factors"]["rho_kg_m3"]   # Newtonian: κ = μ
        h = annulus_force_coefficient(a, b, 1j * omega, nu)
        t = np.arange(1, rec["n_steps"] + 1) * rec["dt_s"]
        # F = −ρπa²s²H X for x = X e^{st}: with x = A sin ωt, F = ρπa²ω²A (C_m sin − C_v cos)
        scale = RHO * math.pi * a * a * omega ** 2 * amp * rec["slab"]["depth_m"]
        force = scale * (h.real * np.sin(omega * t) + h.imag * np.cos(omega * t))
        path = folder / FORCE_FILE
        path.parent.mkdir(parents=True, exist_ok=True)
        lines = ["# Force", "# Time\t(total_x total_y total_z)\t(pressure_x pressure_y "
                 "pressure_z)\t(viscous_x viscous_y viscous_z)"]
        lines += [f"{ti:.10g}\t({fi:.10e} 0 0)\t({fi:.10e} 0 0)\t(0 0 0)"
                  for ti, fi in zip(t, force)]
        path.write_text("\n".join(lines) + "\n")
        (folder / STATUS_FILE).write_text(json.dumps({"state": "done", "wall_time_s": 1.0}))

    return run


def test_iteration_lands_on_the_exact_strip_model(tmp_path):
    spec = UnitSpec("u1", 36.5, 0.0, NU * RHO, RHO, 0.0, n=1.0,
                    numerics=Numerics(mesh_level=0, periods=3.0))
    calls: list[str] = []
    res = run_unit(tmp_path / "u1", spec, run_case=_theory_runner(calls))
    assert res.state == "done", res.error
    unit = spec.unit
    exact = unit.theory_fluid(RHO, NU)
    root, harmonic = unit.decay_root(exact, RHO), unit.harmonic(exact, RHO)
    # harmonic reading at resonance: only the fit's sampling error is left
    assert res.f_n_harmonic == pytest.approx(harmonic.f_n, rel=1e-5)
    assert res.zeta_harmonic == pytest.approx(harmonic.zeta, rel=1e-4)
    # free decay from the two forced points: the continuation's error only
    assert res.f_n == pytest.approx(root.f_n, rel=1e-4)
    assert res.zeta == pytest.approx(root.zeta, rel=2e-3)
    # at resonance, two frequencies at least, within the iteration limit
    last = min(res.iterations, key=lambda it: abs(it["frequency_hz"] / res.f_n_harmonic - 1))
    assert abs(last["frequency_hz"] / res.f_n_harmonic - 1) <= RESONANCE_RTOL
    assert 2 <= len(res.iterations) <= MAX_ITERATIONS
    assert calls[:2] == ["it1-body", "it1-joint"]
    assert read_unit(tmp_path / "u1")["result"]["state"] == "done"


def test_a_rerun_reuses_finished_sub_cases(tmp_path):
    spec = UnitSpec("u2", 18.25, 0.0, NU * RHO, RHO, 0.0, n=1.0)
    first: list[str] = []
    run_unit(tmp_path / "u2", spec, run_case=_theory_runner(first))
    again: list[str] = []
    res = run_unit(tmp_path / "u2", spec, run_case=_theory_runner(again))
    assert res.state == "done" and again == []


def test_impulse_peak_is_the_oscillators_first_maximum():
    # short pulse on a lightly damped oscillator: peak → I/(Mω) · e^{−ζ·atan(1/ζ')/...} ≈ I/(Mω)
    assert impulse_peak(3.0, 1e-6, 160.0, 25.0, 0.0) == pytest.approx(3.0 / (160 * 25), rel=1e-5)
    # damping lowers the peak: x_max = (I/(Mω)) exp(−ζ φ/√(1−ζ²)), φ = atan(√(1−ζ²)/ζ)
    z = 0.3
    phi = math.atan(math.sqrt(1 - z * z) / z)
    expected = 3.0 / (160 * 25) * math.exp(-z * phi / math.sqrt(1 - z * z))
    assert impulse_peak(3.0, 1e-6, 160.0, 25.0, z) == pytest.approx(expected, rel=1e-5)
    # an overdamped oscillator still has its single peak
    assert 0 < impulse_peak(3.0, 0.03, 160.0, 25.0, 2.0) < expected


def test_responses_table_of_unit_runs(tmp_path):
    import pandas as pd

    from drillstring.cfd.units import unit_responses
    from drillstring.zeta_convention import zeta_from_damping

    spec = UnitSpec("run001", 18.25, 0.0, NU * RHO, RHO, 0.0, n=1.0)
    run_unit(tmp_path / "cases" / "run001", spec, run_case=_theory_runner([]))
    runs = pd.DataFrame({"run": ["1", "2"], "case": ["run001", "run002"], "dmin": [18.25, 0.0],
                         "tau": [0.0, 0.0], "kappa": [0.1, 0.1], "rho": [RHO, RHO],
                         "v": [0.0, 0.0]})
    table = unit_responses(tmp_path, runs, ("dmin", "tau", "kappa", "rho", "v"))
    done, pending = table.iloc[0], table.iloc[1]
    assert done["state"] == "done" and pending["state"] == "pending"
    # the element damper is the uniform equivalent's damping per length times the unit length
    assert done["element_damper"] == pytest.approx(done["damping_per_length"] * 9.32, rel=1e-12)
    # and that uniform string has the unit's harmonic ζ (zeta_convention's rule)
    omega = 2 * math.pi * done["f_n_harmonic"]
    w = done["mode_weight"]
    assert zeta_from_damping(done["damping_per_length"], omega, done["modal_mass"] / w,
                             done["added_mass_per_length"]) == pytest.approx(
        done["zeta_harmonic"], rel=1e-6)
    assert done["joint_local_gap"] == pytest.approx(18.25)
    assert done["body_local_gap"] == pytest.approx(18.25 + 19.05)


def test_a_unit_folder_records_its_spec_and_its_status(tmp_path):
    from drillstring.cfd.resonance import write_unit
    from drillstring.cfd.runner import read_status

    spec = UnitSpec("run003", 10.0, 0.0, NU * RHO, RHO, 0.0, n=1.0, amplitude_scale=0.5)
    folder = write_unit(spec, tmp_path / "run003")
    assert UnitSpec.from_record(read_unit(folder)) == spec
    res = run_unit(folder, run_case=_theory_runner([]))        # the spec from unit.json
    status = read_status(folder)
    assert res.state == status["state"] == "done"
    assert status["sub_cases"][:2] == ["it1-body", "it1-joint"]


def test_unit_campaign_cases_collect_export(tmp_path):
    # the campaign stages with method "unit": a folder per run holding its unit.json, the
    # units run (here by the exact-theory runner), the responses with quality states, and an
    # export that keeps every sub-case's record and force history
    import pandas as pd

    from drillstring.cfd import cases, collect, export, folder

    sheet = pd.DataFrame({"run": [1, 2], "dmin": [36.5, 18.25], "tau": [0.0, 0.0],
                          "kappa": [0.1, 0.1], "rho": [RHO, RHO], "v": [0.0, 0.0]})
    units = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
    out = cases.write_cases(sheet, tmp_path / "camp", method="unit", units=units)
    camp = folder.Campaign.open(out)
    assert camp.record["method"] == "unit" and camp.record["unit"]["joint"]["length_m"] == 0.4699
    assert camp.runs["trace"].tolist() == ["cases/run001/unit.json", "cases/run002/unit.json"]
    assert folder.status_table(out)["state"].tolist() == ["pending", "pending"]
    assert UnitSpec.from_record(read_unit(out / "cases/run002")).d_min_mm == pytest.approx(18.25)
    run_unit(out / "cases/run001", run_case=_theory_runner([]))
    table = collect.collect(out)
    assert table["state"].tolist() == ["done", "pending"]
    assert table["method"].eq("unit").all() and (out / "responses.csv").is_file()
    shipped = export.export(out, tmp_path / "shipped")
    readme = (shipped / "README.md").read_text(encoding="utf-8")
    assert "pipe unit" in readme and "**1 done**" in readme and "**1 pending**" in readme
    assert "PARTIAL (1 of 2 runs ended)" in readme.splitlines()[0]
    kept = sorted(p.relative_to(shipped / "cases/run001").as_posix()
                  for p in (shipped / "cases/run001").rglob("*") if p.is_file())
    from drillstring.cfd.resonance import used_iterations

    used = [part["case"] for it in used_iterations(read_unit(out / "cases/run001")["result"][
        "iterations"]) for part in it["parts"].values()]
    assert "unit.json" in kept and len(used) >= 2
    for case in used:   # only the sub-cases the readings come from, their last periods
        assert f"{case}/case.json" in kept
        assert f"{case}/postProcessing/forces/0/force.dat" in kept
    again = collect.collect(shipped, write=False)
    assert again.loc[0, "zeta"] == pytest.approx(table.loc[0, "zeta"], rel=1e-12)


@pytest.mark.openfoam
def test_a_unit_campaign_runs_on_dask_with_openfoam(tmp_path):
    # one power-law unit at coarse numerics, through the campaign's Dask execution
    import pandas as pd

    from drillstring.cfd import cases, collect, execute, folder

    sheet = pd.DataFrame({"run": [1], "dmin": [36.5], "tau": [0.0], "kappa": [0.1],
                          "rho": [1000.0], "v": [0.0]})
    units = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
    out = cases.write_cases(sheet, tmp_path / "camp", method="unit", units=units,
                            numerics={"mesh_level": 0, "steps_per_period": 40, "periods": 3})
    summary = execute.run_campaign(out, jobs=1, progress=False)
    assert (summary.done, summary.failed) == (1, 0)
    assert folder.status_table(out)["state"].tolist() == ["done"]
    row = collect.collect(out).iloc[0]
    assert row["state"] in ("done", "suspect") and row["iterations"] >= 2
    # a power-law fluid of κ = 0.1 Pa·sⁿ at the unit's shear rates: lightly damped, f_n below
    # the bore-fluid-only frequency
    assert 0.001 < row["zeta"] < 0.2 and row["f_n"] < 5.19


@pytest.mark.parametrize("edit", [
    {"factors": "not factors"}, {"unit": {"body": "x"}}, {"numerics": {"cells": "many"}},
    {"factors": {"d_min_mm": "wide", "tau_pa": 0, "kappa_pa_sn": 0.1, "rho_kg_m3": 1000,
                 "v_m_s": 0, "n": 1}}],
    ids=["factors-string", "body-string", "numerics-unknown", "d_min-string"])
def test_a_unit_record_that_is_not_one_fails_its_run_with_the_reason_and_runs_nothing(
        tmp_path, edit):
    # issue 24: a campaign folder is data — a planted unit.json fails its run, recorded,
    # instead of escaping the campaign's task; no sub-case is written or run
    import pandas as pd

    from drillstring.cfd import cases
    from drillstring.cfd.execute import run_one

    sheet = pd.DataFrame({"run": [1], "dmin": [36.5], "tau": [0.0], "kappa": [0.1],
                          "rho": [RHO], "v": [0.0]})
    units = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
    out = cases.write_cases(sheet, tmp_path / "camp", method="unit", units=units)
    run = out / "cases" / "run001"
    (run / "unit.json").write_text(json.dumps({**read_unit(run), **edit}))
    calls: list[str] = []
    try:
        run_unit(run, run_case=_theory_runner(calls))
    except Exception as exc:  # the record is refused before the run starts: a clear error
        from drillstring.errors import SimulationError

        assert isinstance(exc, SimulationError) and "unit record of run" in str(exc)
        assert run_one(str(run))["state"] == "failed"
    else:
        status = json.loads((run / STATUS_FILE).read_text())
        assert status["state"] == "failed" and status["reason"]
    assert calls == [] and not list(run.glob("it*-*"))


def test_a_sub_case_a_unit_record_names_outside_its_folder_is_refused_by_collect_and_export(
        tmp_path):
    # issue 24: every path a campaign names stays inside it — a unit.json's result names its
    # sub-cases, which collect re-analyses and export ships
    import pandas as pd

    from drillstring.cfd import cases, collect, export
    from drillstring.errors import SimulationError

    sheet = pd.DataFrame({"run": [1], "dmin": [36.5], "tau": [0.0], "kappa": [0.1],
                          "rho": [RHO], "v": [0.0]})
    units = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
    out = cases.write_cases(sheet, tmp_path / "camp", method="unit", units=units)
    run = out / "cases" / "run001"
    run_unit(run, run_case=_theory_runner([]))
    finished = read_unit(run)
    for name in ["../../victim", "/etc", "it1-body/../../run002", 7]:
        record = json.loads(json.dumps(finished))
        for it in record["result"]["iterations"]:
            for part in it["parts"].values():
                part["case"] = name
        (run / "unit.json").write_text(json.dumps(record))
        row = collect.collect(out, write=False).iloc[0]
        assert row["state"] == "failed" and "sub-case" in str(row["error"]), name
        with pytest.raises(SimulationError, match="sub-case"):
            export.export(out, tmp_path / "shipped")
        assert [p.name for p in tmp_path.iterdir()] == ["camp"], name
