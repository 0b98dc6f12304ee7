"""Campaign folder, Dask runner, status and collection — on real (coarse) OpenFOAM cases."""

import json
import os

import pandas as pd
import pytest

from drillstring.cfd import campaign
from drillstring.cfd.section import paper_pipe_unit
from drillstring.cfd.theory import predict_section
from drillstring.errors import SimulationError
from rsm.cli.main import main
from rsm.decay import read

#: coarse settings: 768 cells, 40 steps per period, 3 periods (about 5 s of solver per case)
COARSE = {"mesh_level": 0, "periods": 3, "steps_per_period": 40}
SHEET = pd.DataFrame({"run": [1, 2], "dmin": [36.5, 18.25], "tau": [0.0, 5.0],
                      "kappa": [0.01, 1.0], "rho": [1000.0, 1150.0], "v": [0.0, 0.0]})


def test_bad_rows_name_row_and_column(tmp_path):
    with pytest.raises(SimulationError, match=r"row 2 \(line 3\), column 'rho': 'heavy'"):
        campaign.check_sheet(SHEET.assign(rho=[1000.0, "heavy"]), "runs.csv")
    with pytest.raises(SimulationError, match=r"missing factor column\(s\) \['v'\]"):
        campaign.check_sheet(SHEET.drop(columns="v"), "runs.csv")
    with pytest.raises(SimulationError, match=r"repeats run id\(s\) \['1'\]"):
        campaign.check_sheet(SHEET.assign(run=[1, 1]), "runs.csv")
    # a value the case builder refuses: d_min beyond the concentric gap b − a = 36.5 mm
    runs = tmp_path / "runs.csv"
    SHEET.assign(dmin=[50.0, 1.0]).to_csv(runs, index=False)
    with pytest.raises(SimulationError, match=r"runs.csv, row 1 \(line 2, run 1\): .*d_min_mm=50"):
        campaign.write_cases(runs, tmp_path / "c")
    assert not (tmp_path / "c").exists()  # nothing written before every case was built


def test_cases_refuse_an_existing_folder_without_force(tmp_path):
    runs = tmp_path / "runs.csv"
    SHEET.to_csv(runs, index=False)
    out = tmp_path / "campaign"
    assert main(["cfd", "cases", str(runs), "-o", str(out)]) == 0
    assert sorted(p.name for p in (out / "cases").iterdir()) == ["run001", "run002"]
    assert json.loads((out / "cases/run002/case.json").read_text())["factors"]["tau_pa"] == 5.0
    with pytest.raises(SimulationError, match="exists and is not empty; pass --force"):
        campaign.write_cases(runs, out)
    campaign.write_cases(runs, out, force=True, method="free-decay")
    assert campaign.Campaign.open(out).record["method"] == "free-decay"
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(SimulationError, match="not a campaign written by drillrsm"):
        campaign.write_cases(runs, tmp_path / "mine", force=True)
    status = campaign.status_table(out)
    assert status["state"].tolist() == ["pending", "pending"]


def test_unknown_numerics_option_is_refused(tmp_path):
    with pytest.raises(SimulationError, match="numerics option 'mesh' is unknown"):
        campaign.write_cases(SHEET, tmp_path / "c", numerics={"mesh": 1})


@pytest.mark.openfoam
def test_campaign_runs_resumes_records_failures_and_collects(tmp_path):
    out = campaign.write_cases(SHEET, tmp_path / "campaign", numerics=COARSE)
    # A case whose dictionary is broken: OpenFOAM stops with a fatal error → failed, the
    # campaign goes on.
    broken = out / "cases" / "run002" / "system" / "fvSchemes"
    broken.write_text(broken.read_text().replace("backward", "noSuchScheme"))
    summary = campaign.run_campaign(out, jobs=2, progress=False)
    assert (summary.done, summary.failed, summary.skipped) == (1, 1, 0)
    status = campaign.status_table(out).set_index("case")
    assert status.loc["run001", "state"] == "done" and status.loc["run001", "wall_s"] > 0
    assert status.loc["run002", "state"] == "failed"
    assert "noSuchScheme" in campaign.read_status(out / "cases/run002")["log_tail"]

    # Done cases are never rerun; a failed one only with retry_failed.
    stamp = os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns
    again = campaign.run_campaign(out, jobs=1, progress=False)
    assert (again.done, again.failed, again.skipped) == (0, 0, 2)
    assert os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns == stamp

    # --update rewrites the cases not done (the generator's fvSchemes is back), keeps run001.
    campaign.write_cases(SHEET, out, numerics=COARSE, update=True)
    assert "noSuchScheme" not in broken.read_text()
    assert os.stat(out / "cases/run001/drillrsm-status.json").st_mtime_ns == stamp
    with pytest.raises(SimulationError, match="--update needs the campaign's own"):
        campaign.write_cases(SHEET, out, numerics={**COARSE, "periods": 5}, update=True)

    # What a killed run leaves: results but no status → pending, rerun from scratch.
    (out / "cases/run002/postProcessing/forces/0").mkdir(parents=True, exist_ok=True)
    (out / "cases/run002/postProcessing/forces/0/force.dat").write_text("# Time\n0.5 (9 9 9)\n")
    assert campaign.status_table(out).set_index("case").loc["run002", "state"] == "pending"
    third = campaign.run_campaign(out, jobs=1, progress=False)
    assert (third.done, third.failed, third.skipped) == (1, 0, 1)

    table = campaign.collect(out)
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
    assert "**2 done, 0 failed, 0 not run**" in readme and "OpenFOAM v1912" in readme
    runs = pd.read_csv(shipped / "runs.csv")
    assert all((shipped / t).is_file() for t in runs["trace"])
    again = campaign.collect(shipped, write=False)
    assert again["zeta"].to_numpy() == pytest.approx(table["zeta"].to_numpy(), rel=1e-12)


def test_status_and_collect_need_a_campaign_folder(tmp_path):
    with pytest.raises(SimulationError, match="not a campaign folder"):
        campaign.status_table(tmp_path)


@pytest.mark.openfoam
def test_campaign_runs_on_a_dask_cluster_given_by_its_address(tmp_path):
    from distributed import LocalCluster

    out = campaign.write_cases(SHEET.head(1), tmp_path / "campaign",
                               numerics={**COARSE, "periods": 2})
    with LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        summary = campaign.run_campaign(out, scheduler=cluster.scheduler_address,
                                        progress=False)
    assert (summary.done, summary.failed) == (1, 0)
    assert campaign.read_status(out / "cases/run001")["openfoam_version"] == "v1912"


def test_a_wrong_scheduler_address_is_one_clear_error(tmp_path):
    out = campaign.write_cases(SHEET.head(1), tmp_path / "campaign")
    with pytest.raises(SimulationError, match="scheduler 'nowhere' is not understood"):
        campaign.run_campaign(out, scheduler="nowhere", progress=False)
