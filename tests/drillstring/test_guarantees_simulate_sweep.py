"""Issue 24, simulator and sweeps: every size a number can make huge is refused before it is
built, every worker count is bounded by the cores (rsm.limits), and a bad option is one error.

Each test is named after the guarantee it checks (docs/guarantees.md lists them). Peak memory of
the refused probes on the command line is recorded in the issue's note (all under 0.3 GB).
"""

import math

import pytest

from drillstring import presets, simulate
from drillstring.errors import SimulationError
from drillstring.fluid import resolve_model
from drillstring.sweeps.grid import parse_grid, sample_points
from drillstring.sweeps.runner import check_address, connect, open_client
from drillstring.sweeps.uncertainty import propagate
from rsm.cli.main import main
from rsm.limits import raised


def test_the_fluid_noise_knots_of_a_huge_t_end_are_refused_before_they_are_built():
    # issue 24: simulate --t-end 1e9 reached 24 GB building 7.5e8 knots per fluid input
    cfg = presets.reference_2022(drag=None)
    with pytest.raises(SimulationError, match=r"t_end = 1e\+09 s.*DRILLRSM_MAX_MEMORY"):
        simulate(cfg, t_end=1e9)


def test_simulate_with_t_end_1e9_is_one_error_line(tmp_path, capsys):
    assert main(["simulate", "--t-end", "1e9", "-o", str(tmp_path / "r.parquet")]) == 2
    err = capsys.readouterr().err
    assert "memory limit" in err and "Traceback" not in err
    assert not (tmp_path / "r.parquet").exists()


def test_a_worker_count_above_the_cores_is_refused_before_the_store_exists(tmp_path, capsys):
    # issue 24: sweep --workers 100000 grew to 11 GB in 46 minutes without starting a worker
    store = tmp_path / "s"
    code = main(["sweep", "--grid", "rpm=30", "--t-end", "1", "--workers", "100000",
                 "-o", str(store), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and "workers limit" in err and "DRILLRSM_MAX_WORKERS" in err
    assert not store.exists()


@pytest.mark.parametrize("workers", [0, -5, 2.5, True])
def test_a_worker_count_below_one_or_not_whole_is_refused(workers):
    with pytest.raises(SimulationError, match="whole number of worker processes"):
        with connect(None, workers=workers):
            pass


def test_the_worker_limit_can_be_raised_explicitly():
    with raised(workers=3), pytest.raises(SimulationError, match="limit of 3 worker"):
        with connect(None, workers=4):
            pass


def test_a_scheduler_address_with_an_open_bracket_is_a_clear_error():
    # issue 24: --scheduler 'tcp://[::1' was a ValueError traceback from urlsplit
    with pytest.raises(SimulationError, match=r"'tcp://\[::1' is not understood"):
        check_address("tcp://[::1")


@pytest.mark.parametrize("grid", ["rpm=0:nan:1", "rpm=nan", "rpm=0:inf:1", "rpm=inf"])
def test_a_grid_value_or_range_that_is_not_finite_is_refused(grid):
    # issue 24: sweep --grid rpm=0:nan:1 was "ValueError: cannot convert float NaN to integer"
    with pytest.raises(SimulationError, match="finite"):
        parse_grid(grid)


def test_a_grid_range_whose_count_overflows_is_refused_with_its_size():
    with pytest.raises(SimulationError, match="memory limit"):
        parse_grid("rpm=0:1e308:1e-308")


@pytest.mark.parametrize("rtol", ["inf", "1", "-1"])
def test_a_tolerance_outside_zero_to_one_is_refused_before_the_run(tmp_path, capsys, rtol):
    # issue 24: --rtol inf ran until the step size collapsed
    assert main(["simulate", "--fluid", "tau=5", "--t-end", "0.01", "--rtol", rtol,
                 "-o", str(tmp_path / "r.csv")]) == 2
    assert "a relative tolerance lies between 0 and 1" in capsys.readouterr().err


@pytest.mark.parametrize("timeout", [math.inf, math.nan, -1.0])
def test_a_connect_timeout_must_be_finite_and_positive(timeout):
    # issue 24: --connect-timeout inf was a KeyError traceback from dask's time parser
    with pytest.raises(SimulationError, match="finite number of seconds > 0"):
        open_client("tcp://127.0.0.1:1", timeout=timeout)


def test_a_negative_seed_or_an_interval_level_outside_0_1_is_refused_before_the_sweep():
    with pytest.raises(SimulationError, match="seed must be at least 0"):
        sample_points({"tau": (0.0, 1.0)}, 3, seed=-1)
    model = resolve_model("eq6")
    for kw, message in (({"seed": -1}, "seed must be at least 0"),
                        ({"level": 1.5}, "interval level must be in")):
        with pytest.raises(SimulationError, match=message):
            propagate(presets.reference_2022(drag=None), {"damping": model}, 2,
                      store="never-made", **kw)
