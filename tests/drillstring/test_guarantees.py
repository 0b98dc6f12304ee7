"""Issue 15, simulator side: nothing given as data executes, stale locks are taken over, sizes
are checked before allocating, model output is range-checked like fixed values.

Each test is named after the guarantee it checks (docs/guarantees.md lists them).
"""

import json
import math
import os
import re
import socket
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pandas as pd
import pytest

from drillstring import presets, simulate
from drillstring.config import apply_overrides
from drillstring.errors import ModelRangeWarning, SimulationError
from drillstring.fluid import resolve_model
from drillstring.sweeps.grid import grid_points, parse_grid
from drillstring.sweeps.store import SweepStore
from rsm.cli.main import main
from rsm.codegen import compile as compile_model
from rsm.codegen import write_module
from rsm.codegen.compile import compiled_module
from rsm.errors import RsmError
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.transform import Transform

#: Imported, this file leaves a marker beside itself: proof that it ran.
PLANTED = "from pathlib import Path\nPath(__file__).with_suffix('.ran').write_text('ran')\n"
FACTORS = (Factor("dmin", 0, 36.5, "mm"), Factor("tau", 0, 10, "Pa"),
           Factor("kappa", 0, 2, "Pa.s^n"), Factor("rho", 800, 1500, "kg/m^3"),
           Factor("v", 0, 1.5, "m/s"))


def _planted(folder: Path, name: str = "evil.py") -> Path:
    path = folder / name
    path.write_text(PLANTED)
    return path


def test_a_configuration_value_never_imports_a_python_file(tmp_path):
    evil = _planted(tmp_path)
    for spec in (str(evil), evil, f"py:{evil}"):
        with pytest.raises(SimulationError, match="never runs code"):
            simulate(presets.reference_2022(damping=spec, drag=None), t_end=0.01)
    cfg = apply_overrides(presets.reference_2022(drag=None),
                          {"models.damping": "model", "models.damping_model": str(evil)})
    with pytest.raises(SimulationError, match="never runs code"):
        simulate(cfg, t_end=0.01)
    assert not evil.with_suffix(".ran").exists()


def test_a_sweep_spec_or_set_cannot_make_a_python_file_run(tmp_path):
    evil = _planted(tmp_path)
    spec = tmp_path / "spec.toml"
    spec.write_text(f'[base]\n"models.damping" = "model"\n"models.damping_model" = "{evil}"\n'
                    '[grid]\nrpm = [30]\n')
    code = main(["sweep", str(spec), "--t-end", "1", "-o", str(tmp_path / "s1"),
                 "--scheduler", "serial", "--no-progress"])
    code_set = main(["sweep", "--grid", "rpm=30", "--set", "models.damping=model",
                     "--set", f"models.damping_model={evil}", "--t-end", "1",
                     "-o", str(tmp_path / "s2"), "--scheduler", "serial", "--no-progress"])
    assert code == code_set == 1  # the point failed, with the reason stored
    for store in ("s1", "s2"):
        errors = pd.read_parquet(tmp_path / store / "index.parquet")["error"].tolist()
        assert len(errors) == 1 and "never runs code" in errors[0]
    assert not evil.with_suffix(".ran").exists()


def test_simulate_runs_a_generated_module_only_with_the_py_prefix(tmp_path, capsys):
    module = write_module(resolve_model("eq6"), tmp_path / "zeta_gen.py")
    args = ["simulate", "--drag", "none", "--t-end", "0.02", "--no-progress"]
    assert main([*args, "--damping", str(module), "-o", str(tmp_path / "a.csv")]) == 2
    assert "py:" in capsys.readouterr().err and not (tmp_path / "a.csv").exists()
    assert main([*args, "--damping", f"py:{module}", "-o", str(tmp_path / "b.csv")]) == 0
    assert (tmp_path / "b.csv").exists()


def test_a_module_raising_system_exit_is_a_clean_error_not_a_silent_exit(tmp_path, capsys):
    bad = tmp_path / "quits.py"
    bad.write_text("raise SystemExit(0)\n")
    code = main(["simulate", "--damping", f"py:{bad}", "--drag", "none", "--t-end", "0.02",
                 "-o", str(tmp_path / "r.csv"), "--no-progress"])
    assert code == 2
    assert "quits.py: importing the model module raised SystemExit" in capsys.readouterr().err


def _tiny_model():
    return ResponseModel(factors=(Factor("x", 0, 1),), response="y", terms=("Intercept", "x"),
                         coefficients_actual={"Intercept": 1.0, "x": 2.0})


def test_a_planted_cache_module_is_replaced_never_imported(tmp_path):
    folder = tmp_path / "cache"
    folder.mkdir(mode=0o700)
    model = _tiny_model()
    name = f"drillrsm_model_{model.data_hash()[:20]}"
    planted = _planted(folder, f"{name}.py")
    f = compile_model(model, folder=folder)
    assert f(0.25) == 1.5  # y = 1 + 2x, the model's own code
    assert not planted.with_suffix(".ran").exists()
    assert "Path(__file__)" not in planted.read_text()


def test_a_cache_folder_others_can_write_is_refused(tmp_path):
    folder = tmp_path / "shared"
    folder.mkdir()
    folder.chmod(0o777)
    with pytest.raises(RsmError, match="writable by other users"):
        compiled_module(_tiny_model(), folder=folder)


def test_the_default_cache_falls_back_to_a_private_folder(tmp_path, monkeypatch):
    blocker = tmp_path / "not_a_dir"
    blocker.write_text("")
    monkeypatch.delenv("DRILLRSM_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # the usual cache cannot be made
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)
    old = tmp_path / f"drillrsm-codegen-{os.getuid()}"
    old.mkdir()
    old.chmod(0o777)
    module = compiled_module(_tiny_model())
    folder = Path(module.__file__).parent
    assert folder == old and folder.stat().st_mode & 0o777 == 0o700


def _zombie() -> subprocess.Popen:
    """A child that has exited but is not reaped yet (its pid still answers kill(pid, 0))."""
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    stat = Path(f"/proc/{child.pid}/stat")
    for _ in range(500):
        if stat.read_text().rsplit(")", 1)[1].split()[0] == "Z":
            return child
        time.sleep(0.01)
    raise AssertionError("the child did not exit")


def test_a_stale_lock_of_a_killed_sweep_on_this_host_is_taken_over(tmp_path):
    store = SweepStore(tmp_path / "s", "sweep_physics:imbalance_response")
    lock = tmp_path / "s" / "sweep.lock"
    child = _zombie()
    try:
        os.kill(child.pid, 0)  # the pid still exists: the old check called it alive
        lock.write_text(json.dumps({"host": socket.gethostname(), "pid": child.pid,
                                    "started": 0.0}))
        with store.lock():
            assert str(os.getpid()) in lock.read_text()
    finally:
        child.wait()
    # pid reused by a later process (here: this one): its start time differs
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": os.getpid(),
                                "started": 0.0, "boot_ticks": 1}))
    with store.lock():
        assert '"boot_ticks": 1,' not in lock.read_text()
    assert not lock.exists()


def test_a_live_lock_is_still_refused(tmp_path):
    store = SweepStore(tmp_path / "s", "sweep_physics:imbalance_response")
    with store.lock(), pytest.raises(SimulationError, match="another sweep is using"):
        with store.lock():
            pass


def test_a_huge_sweep_grid_is_refused_with_its_size_before_allocating():
    with pytest.raises(SimulationError, match=r"rpm=0:1000000000.0:1 \(1e\+09 values\) would "
                       r"need about 3\.2e\+10 bytes.*DRILLRSM_MAX_MEMORY"):
        parse_grid("rpm=0:1e9:1")
    axes = {name: list(range(3000)) for name in ("rpm", "rho", "tau")}
    with pytest.raises(SimulationError, match=r"3000 x 3000 x 3000 = 2\.7e\+10 points"):
        grid_points(axes)


def test_a_huge_output_rate_is_refused_before_integrating(tmp_path, capsys):
    cfg = presets.reference_2022(damping=10000.0, drag=None, buoyancy=False)
    with pytest.raises(SimulationError, match=r"output_rate = 1e\+09 Hz \(3e\+10 samples\)"):
        simulate(cfg, t_end=30.0, output_rate=1e9)
    assert main(["simulate", "--damping", "fixed:10000", "--drag", "none", "--t-end", "30",
                 "--output-rate", "1e9", "-o", str(tmp_path / "r.csv")]) == 2
    assert "memory limit" in capsys.readouterr().err


def test_an_overdamped_model_runs_and_leaving_the_data_is_warned_with_element_time_factor():
    # ζ = 1e4 % everywhere inside the model's box: an overdamped section, simulated as it is
    # (issue 21: the CFD finds overdamped sections next to the wall), so no warning
    wild = ResponseModel(factors=FACTORS, response="zeta", response_unit="%",
                         terms=("Intercept",), coefficients_actual={"Intercept": 1e4})
    assert presets.reference_2022(damping="zeta:1e4").models.damping_value == 1e4
    cfg = presets.reference_2022(damping=wild, drag=None, fluid="constant")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModelRangeWarning)
        simulate(cfg, t_end=0.02)
    # ρ = 1600 kg/m³ is outside the data (800-1500): the warning names element, time, factor
    dense = apply_overrides(cfg, {"rho": 1600.0})
    with pytest.warns(ModelRangeWarning, match=r"fed rho = 1600 kg/m\^3, outside its data's "
                      r"range \[800, 1500\] kg/m\^3, first at element 1, t = 0 s"):
        simulate(dense, t_end=0.02)


def test_an_in_range_damping_model_gives_no_range_warning():
    cfg = presets.reference_2022(drag=None, fluid="constant")  # Eq. 6, ζ ≈ 17 % at the defaults
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModelRangeWarning)
        simulate(cfg, t_end=0.02)


@pytest.mark.parametrize("cov", [[[1.0, 0.0], [0.0]], [[1.0, 0.0], [0.0, -1.0]],
                                 [[math.nan, 0.0], [0.0, 1.0]]])
def test_an_uncertainty_sweep_refuses_a_broken_covariance(tmp_path, capsys, cov):
    model = {"schema": "drillrsm.model/1", "response": {"name": "zeta", "unit": "%"},
             "factors": [f.to_dict() for f in FACTORS[:1]], "terms": ["Intercept", "dmin"],
             "coefficients": {"coded": {"Intercept": 17.0, "dmin": -1.0}},
             "covariance_coded": cov}
    path = tmp_path / "m.json"
    path.write_text(json.dumps(model))
    code = main(["sweep", "--grid", "rpm=30", "--uncertainty", "2", "--damping-model", str(path),
                 "--t-end", "0.01", "-o", str(tmp_path / "s"), "--scheduler", "serial",
                 "--no-progress"])
    assert code == 2
    assert "covariance_coded" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize("t_end", ["0.3", "nan", "-1"])
def test_casestudy_options_are_checked_before_any_stage_writes(tmp_path, capsys, t_end):
    out = tmp_path / "cs"
    assert main(["casestudy", "--quick", "--t-end", t_end, "-o", str(out)]) == 2
    assert "start-up transient" in capsys.readouterr().err
    assert not out.exists()


def test_a_sqrt_damping_model_with_negative_eta_is_warned_not_squared_silently():
    # sqrt(zeta) = 2 - 0.2 tau: at tau = 15 Pa the polynomial is -1, squared to ζ = 1 %
    model = ResponseModel(factors=FACTORS, response="zeta", response_unit="%",
                          transform=Transform("sqrt"), terms=("Intercept", "tau"),
                          coefficients_actual={"Intercept": 2.0, "tau": -0.2})
    cfg = apply_overrides(presets.reference_2022(damping=model, drag=None, fluid="constant"),
                          {"tau": 15.0})
    with pytest.warns(ModelRangeWarning, match=r"range of its transform sqrt\(zeta\) "
                      r"\(η >= 0\) for the gap dmin_e1 at t = 0 s"):
        simulate(cfg, t_end=0.02)
    in_range = apply_overrides(cfg, {"tau": 5.0})  # η = 1: ζ = 1 %, no transform warning
    with warnings.catch_warnings():
        # (the signed gap passes 36.5 mm, the box's top: that is the range check's warning)
        warnings.filterwarnings("error", message=".*range of its transform",
                                category=ModelRangeWarning)
        simulate(in_range, t_end=0.02)


def test_an_overdamped_element_inside_the_models_data_is_not_called_unphysical():
    # ζ = 150 % at every input: over critical damping, but inside the model's factor box it is
    # what its data say (the CFD measures overdamped units), not an extrapolation: simulated
    # as it is (issue 21), and the only warnings are the range check's, where the string's
    # signed d_min leaves 0-36.5 mm (Quirk 3) and the model is extrapolated
    over = ResponseModel(factors=FACTORS, response="zeta", response_unit="%",
                         terms=("Intercept",), coefficients_actual={"Intercept": 150.0})
    cfg = presets.reference_2022(damping=over, drag=None, fluid="constant")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        simulate(cfg, t_end=0.02)
    texts = [str(w.message) for w in caught if issubclass(w.category, ModelRangeWarning)]
    assert not any("not physical" in t or "150" in t for t in texts)
    assert all(re.search(r"is fed dmin = .* outside its data's range \[0, 36\.5\] mm, "
                         r"first at element \d+, t = ", t) for t in texts)


def test_a_negative_damper_is_called_an_energy_source():
    # ζ = −5 %: R < 0 feeds energy into the lateral motion, whatever the model's data say
    negative = ResponseModel(factors=FACTORS, response="zeta", response_unit="%",
                             terms=("Intercept",), coefficients_actual={"Intercept": -5.0})
    cfg = presets.reference_2022(damping=negative, drag=None, fluid="constant")
    with pytest.warns(ModelRangeWarning, match=r"R = -2882 N·s/m in damping_e1 at t = 0 s "
                      r"\(\d+ samples\); a negative or non-finite damper is an energy source"):
        simulate(cfg, t_end=0.02)
