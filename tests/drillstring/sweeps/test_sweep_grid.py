"""Grid specs, TOML spec files and space-filling samples for sweeps."""

import numpy as np
import pytest

from drillstring.errors import SimulationError
from drillstring.sweeps.grid import (
    grid_points,
    latin_hypercube,
    load_spec,
    parse_grid,
    random_samples,
    value_range,
)


def test_grid_spec_from_the_issue():
    # The issue's example: rpm 30..120 step 10 (10 values) times rho 1000, 1200.
    grid = parse_grid("rpm=30:120:10,rho=1000,1200")
    assert grid == {"rpm": list(range(30, 121, 10)), "rho": [1000, 1200]}
    points = grid_points(grid)
    assert len(points) == 20
    assert points[0] == {"rpm": 30, "rho": 1000} and points[-1] == {"rpm": 120, "rho": 1200}


def test_float_ranges_land_on_the_stop_and_hash_stably():
    # 0.1 steps accumulate binary error; the values must be the decimal ones.
    assert value_range(0.0, 0.3, 0.1) == [0.0, 0.1, 0.2, 0.3]
    assert parse_grid(["v=0.5:1.5:0.25", "kernel.contact.k_w=1e6"]) == {
        "v": [0.5, 0.75, 1.0, 1.25, 1.5], "kernel.contact.k_w": [1e6]}


@pytest.mark.parametrize("spec, words", [
    ("30:120:10", "must start with NAME=VALUES"),
    ("rpm=30:120", "START:STOP:STEP"),
    ("rpm=120:30:10", "right sign"),
    ("rpm=1,rpm=2", "twice"),
    ("rpm=a:b:c", "numeric"),
])
def test_bad_grid_specs_say_what_to_write(spec, words):
    with pytest.raises(SimulationError, match=words):
        parse_grid(spec)


def test_latin_hypercube_puts_one_point_in_every_stratum():
    # The defining property of a Latin hypercube (McKay, Beckman & Conover 1979):
    # each of the n equal strata of every variable holds exactly one point.
    n = 8
    points = latin_hypercube({"tau": (0.0, 10.0), "rho": (1000.0, 1500.0)}, n=n, seed=3)
    tau = np.array([p["tau"] for p in points])
    rho = np.array([p["rho"] for p in points])
    assert sorted(np.floor(tau / 10.0 * n).astype(int)) == list(range(n))
    assert sorted(np.floor((rho - 1000.0) / 500.0 * n).astype(int)) == list(range(n))
    assert points == latin_hypercube({"tau": (0.0, 10.0), "rho": (1000.0, 1500.0)}, n=n, seed=3)


def test_random_samples_stay_inside_their_ranges():
    points = random_samples({"v": (0.0, 1.5)}, n=50, seed=1)
    assert all(0.0 <= p["v"] <= 1.5 for p in points)
    with pytest.raises(SimulationError, match="LOW 2.0 must be below HIGH 1.0"):
        random_samples({"v": (2.0, 1.0)}, n=2)


def test_toml_spec_combines_grid_and_samples(tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        'preset = "corrected"\nt_end = 2.0\n'
        "[base]\nrho = 1200\n"
        '[grid]\nrpm = "30:60:30"\nkappa = [0.5, 1.0]\n'
        '[samples]\nn = 3\nmethod = "random"\nseed = 2\n[samples.ranges]\ntau = [0, 10]\n'
        "[run]\nworkers = 2\n",
        encoding="utf-8")
    loaded = load_spec(spec)
    assert loaded["preset"] == "corrected"
    assert loaded["base"] == {"rho": 1200, "t_end": 2.0}
    assert loaded["run"] == {"workers": 2}
    assert len(loaded["points"]) == 2 * 2 * 3
    assert {p["rpm"] for p in loaded["points"]} == {30, 60}


def test_toml_spec_errors_name_the_file_and_key(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text("[gird]\nrpm = [1]\n", encoding="utf-8")
    with pytest.raises(SimulationError, match=r"bad.toml: unknown key\(s\) \['gird'\]"):
        load_spec(spec)
    with pytest.raises(SimulationError, match="not found"):
        load_spec(tmp_path / "missing.toml")
