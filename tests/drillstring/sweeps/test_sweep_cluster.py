"""Sweeps on real Dask clusters: a scheduler and a worker started as separate processes on
loopback, and the default local cluster."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sweep_physics import BASE, imbalance_response

from drillstring.errors import SimulationError
from drillstring.sweeps import sweep

HERE = Path(__file__).parent
PYTHON_M = [sys.executable, "-m"]


def _start(args, env):
    return subprocess.Popen(args, env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)


def _stop(proc) -> bool:
    """SIGTERM, then SIGKILL after 20 s; True when the process shut down on SIGTERM."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=20)
        return True
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        return False


@pytest.fixture
def external_scheduler(tmp_path):
    """`dask scheduler` + one `dask worker`, each its own process, bound to 127.0.0.1."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH",
                                                                                  "")]))
    info = tmp_path / "scheduler.json"
    scheduler = _start([*PYTHON_M, "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                        "--port", "0", "--no-dashboard", "--scheduler-file", str(info)], env)
    procs = [scheduler]
    try:
        deadline = time.monotonic() + 60
        while not info.exists():
            assert scheduler.poll() is None, scheduler.stderr.read().decode()
            assert time.monotonic() < deadline, "dask scheduler did not start in 60 s"
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written, then its content
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(_start([*PYTHON_M, "distributed.cli.dask_worker", "--scheduler-file",
                             str(info), "--host", "127.0.0.1", "--nworkers", "1", "--nthreads",
                             "1", "--no-dashboard", "--no-nanny"], env))
        yield address
    finally:
        clean = [_stop(proc) for proc in reversed(procs)]
    assert all(clean), "the dask worker/scheduler did not shut down on SIGTERM within 20 s"


def test_sweep_on_a_separately_started_scheduler(tmp_path, external_scheduler):
    grid = {"rpm": [60, 120], "zeta": [0.05, 0.0]}
    res = sweep(BASE, grid=grid, point=imbalance_response, store=tmp_path / "s",
                scheduler=external_scheduler, progress=False)
    assert (res.summary.succeeded, res.summary.failed) == (2, 2)
    ok = res.frame[res.frame["status"] == "ok"]
    # Resonance: r = e / (2 zeta) = 10 mm (simulation-notes.md §5.7).
    assert ok.loc[ok["rpm"] == 120, "amplitude_m"].item() == pytest.approx(0.01, rel=1e-4)
    failed = res.frame[res.frame["status"] == "failed"]
    assert set(failed["zeta"]) == {0.0}
    assert failed["error"].str.contains("undamped rotor has no steady state").all()
    # The worker is another process than this one.
    assert not ok["worker"].str.endswith(f":{os.getpid()}").any()
    with pytest.raises(SimulationError, match="applies to a local cluster only"):
        sweep(BASE, grid=grid, point=imbalance_response, store=tmp_path / "s",
              scheduler=external_scheduler, workers=2, progress=False)


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:9", "tcp://127.0.0.1:1"])
def test_unreachable_scheduler_is_a_clear_error_and_creates_no_store(tmp_path, address):
    # Ports 9 (discard) and 1 on loopback: nothing listens there.
    with pytest.raises(SimulationError, match="could not connect to the Dask scheduler.*2 s"):
        sweep(BASE, grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
              scheduler=address, progress=False, connect_timeout=2)
    assert not (tmp_path / "s").exists()  # checked before the store is created (issue 8)


@pytest.mark.parametrize("address", ["notaurl", "tcp//127.0.0.1:8786", "http://127.0.0.1:8786",
                                     "tcp://:8786", "tcp://127.0.0.1:99999", "tcp://h:1/x"])
def test_malformed_scheduler_address_creates_no_store(tmp_path, address, capsys):
    from rsm.cli.main import main

    with pytest.raises(SimulationError, match="is not understood"):
        sweep(BASE, grid={"rpm": [60]}, point=imbalance_response, store=tmp_path / "s",
              scheduler=address, progress=False)
    rc = main(["sweep", "--grid", "rpm=60", "--scheduler", address, "-o", str(tmp_path / "c"),
               "--no-progress"])
    assert rc == 2 and "is not understood" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


class Unshippable:
    """A configuration value that hashes (to_dict) but cannot be pickled to a worker."""

    def to_dict(self):
        return {"kind": "unshippable"}

    def __reduce__(self):
        raise TypeError("this object stays in its process")


def test_local_cluster_gives_the_serial_results(tmp_path):
    grid = {"rpm": [45, 90, 135]}
    local = sweep(BASE, grid=grid, point=imbalance_response, store=tmp_path / "a", workers=2,
                  points=[{}, {"e": Unshippable()}], progress=False)
    serial = sweep(BASE, grid=grid, point=imbalance_response, store=tmp_path / "b",
                   scheduler="serial", progress=False)
    assert (local.summary.succeeded, local.summary.failed) == (3, 3)
    ok = local.frame[local.frame["status"] == "ok"]
    assert list(ok["amplitude_m"]) == list(serial.frame["amplitude_m"])
    bad = local.frame[local.frame["status"] == "failed"]
    assert bad["error"].str.startswith("not sent to Dask: TypeError").all()
    assert bad["error"].str.contains("ResponseModel or JSON paths").all()


def test_default_local_cluster_binds_to_loopback_only():
    # Issue 8: "a local cluster binds to loopback only".
    from drillstring.sweeps.runner import connect

    with connect(None, workers=1) as client:
        info = client.scheduler_info()
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")
        assert info["workers"] and all(a.startswith("tcp://127.0.0.1:") for a in info["workers"])
        assert all(w["nanny"].startswith("tcp://127.0.0.1:") for w in info["workers"].values())
        assert "//127.0.0.1:" in client.dashboard_link
