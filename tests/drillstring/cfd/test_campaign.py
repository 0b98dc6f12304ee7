"""Campaign folder, Dask runner, status and collection — on real (coarse) OpenFOAM cases."""

import json
import os

import pandas as pd
import pytest

from drillstring.cfd import cases, collect, execute, folder
from drillstring.cfd.section import paper_pipe_unit
from drillstring.cfd.theory import predict_section
from drillstring.errors import SimulationError
from rsm.cli.main import main
from rsm.decay import read

#: coarse settings: 768 cells, 40 steps per period, 3 periods (about 5 s of solver per case)
COARSE = {"mesh_level": 0, "periods": 3, "steps_per_period": 40}
SHEET = pd.DataFrame({"run": [1, 2], "dmin": [36.5, 18.25], "tau": [0.0, 5.0],
                      "kappa": [0.01, 1.0], "rho": [1000.0, 1150.0], "v": [0.0, 0.0]})
UNITS = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
UNIT_OPTIONS = [a for name, unit in UNITS.items() for a in ("--unit", f"{name}={unit}")]


def test_bad_rows_name_row_and_column(tmp_path):
    with pytest.raises(SimulationError, match=r"row 2 \(line 3\), column 'rho': 'heavy'"):
        cases.read_runs(SHEET.assign(rho=[1000.0, "heavy"]), units=UNITS)
    with pytest.raises(SimulationError, match=r"missing column\(s\) \['v'\]"):
        cases.read_runs(SHEET.drop(columns="v"), units={k: u for k, u in UNITS.items()
                                                        if k != "v"})
    with pytest.raises(SimulationError, match=r"repeats run id\(s\) \['1'\]"):
        cases.read_runs(SHEET.assign(run=[1, 1]), units=UNITS)
    # a value the case builder refuses: d_min beyond the concentric gap b − a = 36.5 mm
    runs = tmp_path / "runs.csv"
    SHEET.assign(dmin=[50.0, 1.0]).to_csv(runs, index=False)
    with pytest.raises(SimulationError,
                       match=r"runs.csv, row 1 \(line 2, run 1\): .*d_min = 50 mm"):
        cases.write_cases(runs, tmp_path / "c", units=UNITS)
    assert not (tmp_path / "c").exists()  # nothing written before every case was built


def test_cases_refuse_an_existing_folder_without_force(tmp_path):
    runs = tmp_path / "runs.csv"
    SHEET.to_csv(runs, index=False)
    out = tmp_path / "campaign"
    assert main(["cfd", "cases", str(runs), "-o", str(out), *UNIT_OPTIONS]) == 0
    assert sorted(p.name for p in (out / "cases").iterdir()) == ["run001", "run002"]
    assert json.loads((out / "cases/run002/case.json").read_text())["factors"]["tau_pa"] == 5.0
    with pytest.raises(SimulationError, match="exists and is not empty; pass --force"):
        cases.write_cases(runs, out, units=UNITS)
    cases.write_cases(runs, out, force=True, method="free-decay", units=UNITS)
    assert folder.Campaign.open(out).record["method"] == "free-decay"
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(SimulationError, match="not a campaign written by drillrsm"):
        cases.write_cases(runs, tmp_path / "mine", force=True, units=UNITS)
    status = folder.status_table(out)
    assert status["state"].tolist() == ["pending", "pending"]


def test_unknown_numerics_option_is_refused(tmp_path):
    with pytest.raises(SimulationError, match="numerics option 'mesh' is unknown"):
        cases.write_cases(SHEET, tmp_path / "c", numerics={"mesh": 1}, units=UNITS)


@pytest.mark.openfoam
def test_campaign_runs_resumes_records_failures_and_collects(tmp_path):
    out = cases.write_cases(SHEET, tmp_path / "campaign", numerics=COARSE, units=UNITS)
    # A case whose dictionary is broken: OpenFOAM stops with a fatal error → failed, the
    # campaign goes on.
    broken = out / "cases" / "run002" / "system" / "fvSchemes"
    broken.write_text(broken.read_text().replace("backward", "noSuchScheme"))
    summary = execute.run_campaign(out, jobs=2, progress=False)
    assert (summary.done, summary.failed, summary.skipped) == (1, 1, 0)
    status = folder.status_table(out).set_index("case")
    assert status.loc["run001", "state"] == "done" and status.loc["run001", "wall_s"] > 0
    assert status.loc["run002", "state"] == "failed"
    assert "noSuchScheme" in folder.read_status(out / "cases/run002")["log_tail"]

    # Done cases are never rerun; a failed one only with retry_failed.
    stamp = os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns
    again = execute.run_campaign(out, jobs=1, progress=False)
    assert (again.done, again.failed, again.skipped) == (0, 0, 2)
    assert os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns == stamp

    # --update rewrites the cases not done (the generator's fvSchemes is back), keeps run001.
    cases.write_cases(SHEET, out, numerics=COARSE, update=True, units=UNITS)
    assert "noSuchScheme" not in broken.read_text()
    assert os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns == stamp
    with pytest.raises(SimulationError, match="--update needs the campaign's own"):
        cases.write_cases(SHEET, out, numerics={**COARSE, "periods": 5}, update=True,
                          units=UNITS)

    # What a killed run leaves: results but no status → pending, rerun from scratch.
    (out / "cases/run002/postProcessing/forces/0").mkdir(parents=True, exist_ok=True)
    (out / "cases/run002/postProcessing/forces/0/force.dat").write_text("# Time\n0.5 (9 9 9)\n")
    assert folder.status_table(out).set_index("case").loc["run002", "state"] == "pending"
    third = execute.run_campaign(out, jobs=1, progress=False)
    assert (third.done, third.failed, third.skipped) == (1, 0, 1)

    table = collect.collect(out)
    assert (out / "responses.csv").is_file()
    assert table["state"].tolist() == ["done", "done"] and table["error"].fillna("").eq("").all()
    rerun = read(out / "cases/run002")  # the stale history went with the reset: one segment
    assert len(rerun.meta["segments"]) == 1 and rerun.meta["duplicates_removed"] == 0
    assert len(rerun) == json.loads((out / "cases/run002/case.json").read_text())["n_steps"]
    assert table["zeta_percent"].to_numpy() == pytest.approx(100 * table["zeta"].to_numpy())
    water = table.iloc[0]
    exact = predict_section(paper_pipe_unit(), 1000.0, 0.01 / 1000.0)
    # Chen, Wambsganss & Jendrzejczyk (1976) exact linear theory (drillstring.cfd.theory):
    # the frequency is a mass effect and is right even on this coarse mesh ...
    assert water["f_n"] == pytest.approx(exact.f_n, rel=0.005)
    # ... the damping needs the validated time step (probe notes: ζ is a time-step effect);
    # at 40 steps per period it is low but of the right size.
    assert 0.5 * exact.zeta < water["zeta"] < 1.1 * exact.zeta
    assert table.iloc[1]["zeta"] > 10 * water["zeta"]  # κ = 1 Pa·sⁿ, τ₀ = 5 Pa: far more damped

    # The export keeps records and traces (and run001's dictionaries): it collects alike.
    shipped = tmp_path / "shipped"
    assert main(["cfd", "export", str(out), str(shipped)]) == 0
    assert (shipped / "cases/run001/system/controlDict").is_file()
    assert not (shipped / "cases/run002/system").exists()
    assert not list(shipped.rglob("log.*")) and not list(shipped.rglob("polyMesh"))
    readme = (shipped / "README.md").read_text()
    assert "**2 done**, **0 failed**, **0 running**, **0 pending**." in readme
    assert "OpenFOAM version(s): v1912" in readme and f"(os.cpu_count): {os.cpu_count()}" in readme
    runs = pd.read_csv(shipped / "runs.csv")
    assert all((shipped / t).is_file() for t in runs["trace"])
    again = collect.collect(shipped, write=False)
    assert again["zeta"].to_numpy() == pytest.approx(table["zeta"].to_numpy(), rel=1e-12)


def test_status_and_collect_need_a_campaign_folder(tmp_path):
    with pytest.raises(SimulationError, match="not a campaign folder"):
        folder.status_table(tmp_path)


@pytest.mark.openfoam
def test_campaign_runs_on_a_dask_cluster_given_by_its_address(tmp_path):
    from distributed import LocalCluster

    out = cases.write_cases(SHEET.head(1), tmp_path / "campaign",
                            numerics={**COARSE, "periods": 2}, units=UNITS)
    with LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        summary = execute.run_campaign(out, scheduler=cluster.scheduler_address,
                                        progress=False)
    assert (summary.done, summary.failed) == (1, 0)
    assert folder.read_status(out / "cases/run001")["openfoam_version"] == "v1912"


def test_a_wrong_scheduler_address_is_one_clear_error(tmp_path):
    out = cases.write_cases(SHEET.head(1), tmp_path / "campaign", units=UNITS)
    with pytest.raises(SimulationError, match="scheduler 'nowhere' is not understood"):
        execute.run_campaign(out, scheduler="nowhere", progress=False)


def test_a_design_in_metres_gives_the_same_gaps_as_one_in_mm(tmp_path):
    # issue 19, reproducer 1: `drillrsm design bbd --factor dmin:0:0.0365:m ...` then
    # `drillrsm cfd cases` wrote every case at the 2 mm minimum gap (the CFD stage read the
    # sheet with its own mm table). The .design.json says metres; the cases must agree with
    # the same design made in mm (eccentricity e = (b − a) − d_min, 36.5 mm concentric).
    factors = {"mm": "dmin:0:36.5:mm", "m": "dmin:0:0.0365:m"}
    gaps = {}
    for unit, dmin in factors.items():
        sheet = tmp_path / f"{unit}.csv"
        assert main(["design", "bbd", "--factor", dmin, "--factor", "tau:0:10:Pa",
                     "--factor", "kappa:0:2:Pa*s^n", "--factor", "rho:800:1500:kg/m^3",
                     "--factor", "v:0:1.5:m/s", "--seed", "1", "-o", str(sheet)]) == 0
        out = tmp_path / f"campaign-{unit}"
        assert main(["cfd", "cases", str(sheet), "-o", str(out), "--no-progress"]) == 0
        runs = pd.read_csv(out / "runs.csv")
        gaps[unit] = [json.loads((out / "cases" / c / "case.json").read_text())
                      ["d_min_simulated_mm"] for c in runs["case"]]
        ecc = [json.loads((out / "cases" / c / "case.json").read_text())["eccentricity_m"]
               for c in runs["case"]]
        assert max(ecc) == pytest.approx(0.0365 - 0.002, abs=1e-12)
        assert min(ecc) == pytest.approx(0.0, abs=1e-12)
    assert gaps["m"] == pytest.approx(gaps["mm"], rel=1e-12)
    assert sorted(set(gaps["m"])) == pytest.approx([2.0, 18.25, 36.5], rel=1e-12)


def test_a_sheet_without_units_is_refused_and_names_the_fix(tmp_path):
    runs = tmp_path / "runs.csv"
    SHEET.to_csv(runs, index=False)
    with pytest.raises(SimulationError, match=r"runs\.csv: the unit of column 'dmin' is not "
                                              r"known: runs\.design\.json .* --unit dmin=UNIT"):
        cases.write_cases(runs, tmp_path / "c")
    assert not (tmp_path / "c").exists()
    with pytest.raises(SimulationError, match=r"'trace' is a column the toolkit writes itself"):
        cases.write_cases(SHEET.assign(trace="x.dat"), tmp_path / "c", units=UNITS)
    with pytest.raises(SimulationError, match=r"'case' is a column the toolkit writes itself"):
        cases.write_cases(SHEET.assign(case="mine"), tmp_path / "c", units=UNITS)


def test_cases_defaults_are_the_shipped_campaigns_numerics():
    from dataclasses import asdict

    from drillstring.cfd.case import Numerics
    from rsm.datasets import data_dir

    shipped = json.loads((data_dir() / "openfoam_campaign" / "campaign.json").read_text())
    defaults = asdict(Numerics())
    # a setting newer than the shipped record is at its neutral default (None: the level's)
    assert {k: defaults[k] for k in shipped["numerics"]} == shipped["numerics"]
    assert all(defaults[k] is None for k in defaults.keys() - shipped["numerics"].keys())


def test_status_says_running_for_a_case_its_live_process_runs(tmp_path):
    from drillstring.cfd.runner import STATUS_FILE
    from drillstring.locking import this_process

    out = cases.write_cases(SHEET, tmp_path / "campaign", units=UNITS)
    running = {"state": "running", "started_utc": "now", "process": this_process()}
    (out / "cases/run001" / STATUS_FILE).write_text(json.dumps(running))
    killed = {**running, "process": {**this_process(), "pid": 2 ** 22 + 12345}}
    (out / "cases/run002" / STATUS_FILE).write_text(json.dumps(killed))
    assert folder.status_table(out)["state"].tolist() == ["running", "pending"]
    assert main(["cfd", "status", str(out)]) == 0


def test_the_shipped_campaign_collects_to_its_shipped_responses(tmp_path):
    import shutil

    from rsm.datasets import data_dir

    shipped = data_dir() / "openfoam_campaign"
    copy = tmp_path / "shipped"
    shutil.copytree(shipped, copy)
    table = collect.collect(copy)
    assert table.attrs["units"]["dmin"] == "mm"
    # Every value as the shipped responses.csv has it, to the last printed digit; only the
    # flags may have gained ones the forced analysis learnt after the campaign was
    # collected (e.g. 'sideways'), never lost one.
    got, want = (pd.read_csv(d / "responses.csv", dtype=str, keep_default_na=False)
                 for d in (copy, shipped))
    assert list(got.columns) == list(want.columns)
    values = [c for c in want.columns if c != "flags"]
    assert got[values].equals(want[values])
    for new, old in zip(got["flags"], want["flags"], strict=True):
        assert set(filter(None, old.split(";"))) <= set(new.split(";")), (old, new)


@pytest.mark.openfoam
def test_the_campaign_command_writes_runs_and_exports_in_one_go(tmp_path):
    runs = tmp_path / "runs.csv"
    SHEET.head(1).to_csv(runs, index=False)
    argv = ["cfd", "campaign", "--runs", str(runs), *UNIT_OPTIONS, "--work",
            str(tmp_path / "work"), "-o", str(tmp_path / "shipped"), "--jobs", "1",
            "--no-progress", *[a for k, v in {**COARSE, "periods": 2}.items()
                               for a in ("--numerics", f"{k}={v}")]]
    assert main(argv) == 0
    shipped = tmp_path / "shipped"
    readme = (shipped / "README.md").read_text()
    assert "**1 done**" in readme and "drillrsm cfd campaign --jobs 2 --method forced" in readme
    assert (shipped / "runs.design.json").is_file()
    assert collect.collect(shipped, write=False)["state"].tolist() == ["done"]
    # run again: the work folder is reused, nothing reruns
    assert main(argv) == 0
