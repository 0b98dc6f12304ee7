"""Sweep reports: figures and tables from a plain sweep and from an uncertainty run."""

import re

import pytest
from sweep_physics import BASE, FLUID, fluid_damped_rotor, imbalance_response

from drillstring.errors import SimulationError
from drillstring.sweeps import sweep
from drillstring.sweeps.report import write_report
from drillstring.sweeps.uncertainty import propagate
from rsm import Factor, ResponseModel


def test_report_of_a_two_parameter_sweep(tmp_path):
    res = sweep(BASE, grid="rpm=60,120,180,zeta=0.05,0.1,0", point=imbalance_response,
                store=tmp_path / "s", scheduler="serial", progress=False)
    page = write_report(res, tmp_path / "report.html")
    text = page.read_text()
    assert "9 points: 6 succeeded, 3 failed, 0 skipped" in text
    # The PNGs live in a folder of their own beside the page, at print resolution.
    assert not list(tmp_path.glob("*.png"))
    pngs = sorted(p.name for p in (tmp_path / "report_figures").glob("*.png"))
    # One figure per metric group (each metric its own group here) against the primary
    # swept parameter (rpm and zeta have three values each: the first, rpm).
    assert pngs == ["amplitude_m_vs_rpm.png", "analytic_m_vs_rpm.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
               for p in (tmp_path / "report_figures").glob("*.png"))
    # Each figure is embedded in the page (rsm.report blocks) and named by its PNG.
    assert text.count("data:image/png;base64,") == len(pngs)
    assert set(re.findall(r"\(report_figures/([a-z_]+\.png)\)", text)) == set(pngs)
    # The page opens with a summary: counts, swept ranges with units, each metric's range.
    first = re.search(r'<section id="([^"]+)"><h2>(.*?)</h2>', text).group(2)
    assert first == "Summary"
    assert "<dt>rpm [rev/min]</dt><dd>60 to 180 (3 values)</dd>" in text
    assert "<td>amplitude_m</td>" in text or "amplitude_m" in text.split("</section>", 1)[0]
    assert "Results from the sweep store" in text and "Store store" not in text
    assert "Failed points" in text and "undamped rotor has no steady state" in text
    # Resonance row of the table: e / (2 zeta) = 10 mm at zeta 0.05 (simulation-notes.md §5.7).
    assert "<td>0.01</td>" in text
    with pytest.raises(SimulationError, match="exists.*force"):
        write_report(res, page)


def test_report_of_an_uncertainty_run_shows_intervals(tmp_path):
    # A one-factor damping model with a known covariance (ζ in percent over rho).
    model = ResponseModel(factors=(Factor("rho", 800, 1500, "kg/m^3"),), response="zeta",
                          terms=("Intercept", "rho"), response_unit="%",
                          coefficients_coded={"Intercept": 5.0, "rho": 1.0},
                          covariance_coded=((0.04, 0.0), (0.0, 0.01)))
    config = {**BASE, **FLUID, "rpm": 120.0, "periods": 20, "damping": model}
    res = propagate(config, {"damping": model}, 6, grid={"rho": [800.0, 1500.0]},
                    store=tmp_path / "s", point=fluid_damped_rotor, scheduler="serial",
                    progress=False)
    intervals = res.intervals()
    assert list(intervals["n"].unique()) == [6]
    page = write_report(res, tmp_path / "u.html")
    text = page.read_text()
    assert "95% intervals over coefficient samples" in text
    assert (tmp_path / "u_figures" / "zeta_vs_rho.png").exists()
    assert "<h1>Uncertainty report</h1>" in text and "Widest 95% interval" in text
    single = propagate(config, {"damping": model}, 6, store=tmp_path / "t",
                       point=fluid_damped_rotor, scheduler="serial", progress=False)
    write_report(single, tmp_path / "one.html")
    assert (tmp_path / "one_figures" / "zeta.png").exists()


def test_report_refuses_to_overwrite_figures_without_force(tmp_path):
    res = sweep(BASE, grid="rpm=60,120", point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    page = write_report(res, tmp_path / "r.html")
    png = tmp_path / "r_figures" / "amplitude_m_vs_rpm.png"
    before = png.read_bytes()
    page.unlink()  # the page is gone, its figures are not: still the user's files
    with pytest.raises(SimulationError, match=r"r_figures/amplitude_m_vs_rpm\.png.*force"):
        write_report(res, page)
    assert not page.exists() and png.read_bytes() == before
    write_report(res, page, force=True)
    assert page.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sweep_figures_do_not_use_pyplot(tmp_path):
    from drillstring.sweeps.figures import metric_groups, plot_sweep_group

    res = sweep(BASE, grid="rpm=60,120", point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    fig = plot_sweep_group(res.frame, "rpm", metric_groups(["amplitude_m"])[0], ["rpm"])
    assert fig.canvas.manager is None  # not registered with pyplot: no backend switch needed


def test_axes_carry_units_of_parameters_and_simulator_metrics():
    import pandas as pd

    from drillstring import presets, simulate
    from drillstring.sweeps.figures import (
        metric_groups,
        metric_label,
        plot_interval_group,
        plot_sweep_group,
    )

    names = list(simulate(presets.corrected(t_end=0.05, fluid="constant")).metrics())
    # Every simulator metric has an SI unit (drillstring.result table; contact_* metrics:
    # count of onsets 1, duration s, impulse ∫|F|dt N·s, peak N).
    assert all(metric_label(n).endswith("]") for n in names), names
    assert metric_label("hook_load_mean") == "hook_load_mean [N]"
    assert metric_label("contact_count") == "contact_count [1]"
    # 50 metrics in 5 groups: bending-moment std and p2p over the 21 joints, contact, hook
    # load, WOB — one figure each instead of 50 (issue 23: a 100-figure page)
    groups = metric_groups(names)
    assert [g.name for g in groups] == ["bending_moment_std", "bending_moment_p2p", "contact",
                                        "hook_load", "wob"]
    assert [len(g.members) for g in groups] == [21, 21, 4, 2, 2]
    frame = pd.DataFrame({"status": "ok", "rpm": [30.0, 60.0], "rho": [1000.0, 1000.0],
                          "bending_moment_j11_std": [1.0, 2.0]})
    group = metric_groups(["bending_moment_j11_std"])[0]
    ax = plot_sweep_group(frame, "rpm", group, ["rpm", "rho"]).axes[0]
    assert (ax.get_xlabel(), ax.get_title()) == ("rpm [rev/min]", "j11")
    assert group.title == "bending_moment_j*_std [N·m] at each joint j"
    intervals = pd.DataFrame({"metric": "contact_impulse", "rho": [1000.0, 1200.0],
                              "median": 1.0, "lower": 0.5, "upper": 1.5})
    ax = plot_interval_group(intervals, "rho", metric_groups(["contact_impulse"])[0], ["rho"],
                             0.95).axes[0]
    assert ax.get_xlabel() == "rho [kg/m³]"
    assert ax.get_title() == "contact_impulse [N·s]"


def test_report_says_what_was_run(tmp_path):
    from drillstring import presets
    from drillstring.sweeps.report import run_facts

    res = sweep(BASE, grid="rpm=60,120", point=imbalance_response, store=tmp_path / "s",
                scheduler="serial", progress=False)
    about = run_facts(presets.corrected(t_end=5.0), "corrected", ["rpm"])
    assert about["Preset"] == "corrected" and about["Simulated time"] == "5 s"
    # the metrics window leaves out the start-up, as the case study's metrics do
    assert about["Metrics window"] == "t ≥ 0.5 s (the start-up left out) of 5 s"
    text = write_report(res, tmp_path / "r.html", about=about).read_text()
    assert re.findall("<h2>(.*?)</h2>", text)[0] == "What was run"
    for key in ("Preset", "Damping", "Drag", "Buoyancy", "Fluid", "Metrics window"):
        assert f"<dt>{key}</dt>" in text


def test_a_sweep_shorter_than_the_start_up_is_refused_before_it_runs(tmp_path):
    from drillstring import presets

    with pytest.raises(SimulationError, match=r"t_end = 0.3 s ends within the 0.5 s start-up"):
        sweep(presets.corrected(t_end=0.3, fluid="constant"), grid="rpm=30",
              store=tmp_path / "s", scheduler="serial", progress=False)
    assert not (tmp_path / "s").exists()
