"""The simulator's user interface: CLI argument checks, result files, plots and summaries.

Sources: issue 6 (CLI contract, saved columns in SI units) and
drillstring-reference-model.md ("spec") §10.3 (the file's plots), §13.2-2.
"""

from __future__ import annotations

import argparse

import pytest

from drillstring.cli.simulate import parse_fluid


def test_fluid_option_names_the_bad_value():
    assert parse_fluid("rho=1200, v=1") == {"rho": 1200.0, "v": 1.0}
    with pytest.raises(argparse.ArgumentTypeError, match="'abc' is not a number; give rho in "
                                                         "kg/m\\^3, e.g. rho=1000"):
        parse_fluid("rho=abc")
    with pytest.raises(argparse.ArgumentTypeError, match="NAME one of"):
        parse_fluid("density=1000")


@pytest.fixture(scope="module")
def short_run():
    """0.05 s of the reference FixedDamping case (spec §13.1: R = 1e4 N·s/m, no fluid forces)."""
    from drillstring import presets, simulate

    return simulate(presets.reference_2022(damping=10000.0, drag=None, buoyancy=False),
                    t_end=0.05, output_rate=200)


def test_plot_writes_png_atomically_without_touching_the_backend(short_run, tmp_path):
    import matplotlib
    from matplotlib.figure import Figure

    from drillstring import SimulationError

    backend = matplotlib.get_backend()
    fig = short_run.plot(["hook_load", "top_speed"], path=tmp_path / "run.png")
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    assert fig.axes[0].get_ylabel() == "hook_load [N]"
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"
    assert matplotlib.get_backend() == backend
    before = (tmp_path / "run.png").stat().st_mtime_ns
    with pytest.raises(SimulationError, match="exists; pass force=True"):
        short_run.plot(["hook_load"], path=tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_mtime_ns == before
    short_run.plot(["hook_load"], path=tmp_path / "run.png", force=True)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
