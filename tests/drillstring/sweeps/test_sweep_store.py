"""The sweep store and runner: hashing, failures, resume, and a sweep killed mid-way."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest
import sweep_physics
from sweep_physics import BASE, imbalance_response

from drillstring.errors import SimulationError
from drillstring.sweeps import SweepStore, config_key, sweep

HERE = Path(__file__).parent


def test_key_is_the_hash_of_the_full_canonical_configuration():
    # Same configuration written in another order or with an int for a float → same key;
    # any changed field → another key.
    assert config_key({"rpm": 60, "rho": 1200.0}) == config_key({"rho": 1200.0, "rpm": 60})
    assert config_key({"rpm": 60}) != config_key({"rpm": 61})
    with pytest.raises(SimulationError, match="finite number"):
        config_key({"rpm": float("nan")})


def test_serial_sweep_matches_the_analytic_imbalance_response(tmp_path):
    # Resonance at rpm = 60 f_n = 120: r = e / (2 zeta) = 10 mm (simulation-notes.md §5.7).
    res = sweep(BASE, grid={"rpm": [60, 120, 180]}, point=imbalance_response,
                store=tmp_path / "s", scheduler="serial", progress=False)
    assert (res.summary.succeeded, res.summary.failed, res.summary.skipped) == (3, 0, 0)
    frame = res.frame
    assert list(frame["rpm"]) == [60, 120, 180]
    assert frame.loc[1, "amplitude_m"] == pytest.approx(BASE["e"] / (2 * BASE["zeta"]), rel=1e-4)
    assert frame["amplitude_m"].to_numpy() == pytest.approx(frame["analytic_m"].to_numpy(),
                                                            rel=1e-4)


def test_time_series_are_stored_per_point_when_asked(tmp_path):
    res = sweep(BASE, grid={"rpm": [120]}, point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", series=True, progress=False)
    trace = res.store.series(res.frame.loc[0, "point_id"])
    assert list(trace.columns) == ["t", "x"]
    assert trace["x"].abs().max() == res.frame.loc[0, "amplitude_m"]
    plain = sweep(BASE, grid={"rpm": [90]}, point=imbalance_response, store=tmp_path / "s",
                  scheduler="serial", progress=False)
    with pytest.raises(SimulationError, match="no time series stored.*series=True"):
        plain.store.series(plain.frame.loc[0, "point_id"])


def test_a_failed_point_is_recorded_and_the_sweep_goes_on(tmp_path):
    res = sweep(BASE, grid="zeta=0.05,0,0.1", point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    assert (res.summary.succeeded, res.summary.failed) == (2, 1)
    bad = res.frame[res.frame["status"] == "failed"].iloc[0]
    assert bad["zeta"] == 0
    assert "ValueError: zeta = 0: an undamped rotor has no steady state" in bad["error"]
    assert "sweep_physics.py" in bad["error"]
    # On resume the failed point runs again; the finished ones are skipped.
    again = sweep(BASE, grid="zeta=0.05,0,0.1", point=imbalance_response, store=tmp_path / "s",
                  scheduler="serial", progress=False)
    assert (again.summary.succeeded, again.summary.failed, again.summary.skipped) == (0, 1, 2)


def test_resume_false_recomputes_only_with_force(tmp_path):
    kw = dict(grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
              scheduler="serial", progress=False)
    sweep(BASE, **kw)
    with pytest.raises(SimulationError, match="already stored.*force"):
        sweep(BASE, resume=False, **kw)
    res = sweep(BASE, resume=False, force=True, **kw)
    assert (res.summary.succeeded, res.summary.skipped) == (1, 0)


def test_store_refuses_other_directories_and_other_point_functions(tmp_path):
    (tmp_path / "user").mkdir()
    (tmp_path / "user" / "notes.txt").write_text("mine")
    with pytest.raises(SimulationError, match="not empty and is not a sweep store"):
        SweepStore(tmp_path / "user", "m:f")
    SweepStore(tmp_path / "s", "m:f")
    with pytest.raises(SimulationError, match="point function 'm:f', not 'm:g'"):
        SweepStore(tmp_path / "s", "m:g")
    with pytest.raises(SimulationError, match=r"not in the configuration"):
        sweep(BASE, grid="rpmm=60", point=imbalance_response, store=tmp_path / "t",
              scheduler="serial", progress=False)


def test_duplicate_points_run_once(tmp_path):
    # 60 and 60.0 are the same configuration (same canonical JSON number).
    res = sweep(BASE, points=[{"rpm": 60}, {"rpm": 60}, {"rpm": 90}], point=imbalance_response,
                store=tmp_path / "s", scheduler="serial", progress=False)
    assert res.summary.total == 2 and len(res.frame) == 2


KILLED_RUN = """
import sys
sys.path.insert(0, {here!r})
from sweep_physics import BASE, imbalance_response
from drillstring.sweeps import sweep
if __name__ == "__main__":
    sweep(dict(BASE, periods=250), grid={{"rpm": {rpms!r}}}, point=imbalance_response,
          store={store!r}, scheduler="processes", workers=1, progress=False)
"""


def _kill_after(source: str, script: Path, store: Path, n: int) -> int:
    """Run ``source`` as a script; SIGTERM its session once ``n`` points are stored.

    Returns how many points were stored when it died.
    """
    script.write_text(textwrap.dedent(source))
    proc = subprocess.Popen([sys.executable, str(script)], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 90
        while len(list((store / "points").glob("*.parquet"))) < n:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, f"the sweep wrote fewer than {n} points in 90 s"
            time.sleep(0.02)
    finally:
        # The whole session: the sweep and the Dask worker processes it started.
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
    return len(list((store / "points").glob("*.parquet")))


def test_killed_sweep_resumes_without_losing_or_duplicating_points(tmp_path):
    rpms = [30, 50, 70, 90, 110, 130, 150, 170]
    base = dict(BASE, periods=250)
    reference = sweep(base, grid={"rpm": rpms}, point=imbalance_response,
                      store=tmp_path / "reference", scheduler="serial", progress=False)
    store = tmp_path / "killed"
    finished = _kill_after(KILLED_RUN.format(here=str(HERE), rpms=rpms, store=str(store)),
                           tmp_path / "run.py", store, 3)
    assert 3 <= finished < len(rpms), "kill the sweep while points are still to run"

    resumed = sweep(base, grid={"rpm": rpms}, point=imbalance_response, store=store,
                    scheduler="serial", progress=False)
    assert resumed.summary.skipped == finished
    assert resumed.summary.succeeded == len(rpms) - finished
    files = sorted(p.stem for p in (store / "points").glob("*.parquet"))
    assert files == sorted(resumed.frame["point_id"]) and len(set(files)) == len(rpms)
    index = pd.read_parquet(store / "index.parquet")
    assert sorted(index["point_id"]) == files
    columns = ["point_id", "rpm", "amplitude_m", "analytic_m"]
    pd.testing.assert_frame_equal(resumed.frame[columns], reference.frame[columns])
    assert sweep_physics.analytic_amplitude(dict(base, rpm=130)) == pytest.approx(
        float(resumed.frame.loc[rpms.index(130), "amplitude_m"]), rel=1e-4)


KILLED_SIMULATION = """
from drillstring import presets
from drillstring.sweeps import sweep
from drillstring.sweeps.points import simulate_point
if __name__ == "__main__":
    sweep(presets.corrected(t_end=0.05, fluid="constant"), points={points!r},
          point=simulate_point, store={store!r}, scheduler="processes", workers=1,
          progress=False)
"""


def test_killed_simulator_sweep_resumes_to_the_uninterrupted_results(tmp_path):
    # The real point function (drillstring.simulate of a StringConfig): three 0.05 s runs,
    # then a 4 s one (~1.1 s of wall time) that is still running when the sweep is killed.
    # Metrics of the whole run (shorter than the start-up the default point leaves out).
    from drillstring import presets
    from drillstring.sweeps.points import simulate_point

    points = [{"rpm": 30.0}, {"rpm": 60.0}, {"rpm": 90.0}, {"rpm": 120.0, "t_end": 4.0}]
    base = presets.corrected(t_end=0.05, fluid="constant")
    reference = sweep(base, points=points, point=simulate_point, store=tmp_path / "reference",
                      scheduler="serial", progress=False)
    assert reference.summary.succeeded == len(points)
    store = tmp_path / "killed"
    finished = _kill_after(KILLED_SIMULATION.format(points=points, store=str(store)),
                           tmp_path / "run.py", store, 3)
    assert finished == 3, "the long point must still be running when the sweep is killed"
    resumed = sweep(base, points=points, point=simulate_point, store=store, scheduler="serial",
                    progress=False)
    assert (resumed.summary.skipped, resumed.summary.succeeded) == (3, 1)
    files = sorted(p.stem for p in (store / "points").glob("*.parquet"))
    assert files == sorted(resumed.frame["point_id"]) and len(set(files)) == len(points)
    metrics = reference.metrics
    assert "bending_moment_j11_std" in metrics
    # Each point equals the uninterrupted run's, whichever process computed it.
    pd.testing.assert_frame_equal(resumed.frame[["point_id", *metrics]],
                                  reference.frame[["point_id", *metrics]], rtol=1e-12)


def test_sweep_result_prints_readably(tmp_path):
    res = sweep(BASE, grid="rpm=60,120,180,zeta=0.05,0.1,0", point=imbalance_response,
                store=tmp_path / "s", scheduler="serial", progress=False)
    assert repr(res) == (f"<SweepResult {str(tmp_path / 's')!r}: 6 succeeded, 3 failed, "
                         "0 skipped; parameters ['rpm', 'zeta']>")
    text = str(res)
    lines = text.splitlines()
    assert lines[:5] == [f"Sweep store {tmp_path / 's'}",
                         "  9 points: 6 succeeded, 3 failed, 0 skipped (already in the store)",
                         "  parameters: rpm, zeta", "  metrics (2): amplitude_m, analytic_m",
                         "first 5 of 9 rows:"]
    assert lines[5].split() == ["status", "rpm", "zeta", "amplitude_m", "analytic_m"]
    assert len(lines) == 11 and "DataFrame" not in text and " at 0x" not in text
    # Resonance row: e / (2 zeta) = 10 mm at zeta 0.05 (simulation-notes.md §5.7).
    assert lines[9].split()[:4] == ["ok", "120", "0.05", "0.01"]


def test_two_sweeps_never_share_a_store(tmp_path):
    store = SweepStore(tmp_path / "s", "sweep_physics:imbalance_response")
    with store.lock() as lock:
        assert lock.exists() and str(os.getpid()) in lock.read_text()
        with pytest.raises(SimulationError, match="another sweep is using this store"):
            sweep(BASE, grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
                  scheduler="serial", progress=False)
    assert not lock.exists()
    res = sweep(BASE, grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    assert res.summary.succeeded == 1 and not lock.exists()


def test_lock_of_a_killed_sweep_is_taken_over(tmp_path):
    import json
    import socket

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    store = SweepStore(tmp_path / "s", "sweep_physics:imbalance_response")
    (tmp_path / "s" / "sweep.lock").write_text(
        json.dumps({"host": socket.gethostname(), "pid": dead.pid, "started": 0.0}))
    res = sweep(BASE, grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    assert res.summary.succeeded == 1
    assert not (tmp_path / "s" / "sweep.lock").exists()
    assert store.keys() == set(res.frame["point_id"])


def test_a_store_written_before_the_package_rename_still_resumes(tmp_path):
    # the package was drillstring.sweep until the function and the package were told apart
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "sweep.json").write_text(
        '{"schema": "drillrsm.sweep/1", "point": "drillstring.sweep.points:simulate_point"}')
    SweepStore(tmp_path / "s", "drillstring.sweeps.points:simulate_point")
    with pytest.raises(SimulationError, match="point function"):
        SweepStore(tmp_path / "s", "drillstring.sweeps.points:other")
