"""Issue 24, CFD stage: a campaign folder is data — nothing in it runs, nothing escapes it.

Each test is named after the guarantee it checks (docs/guarantees.md lists them). The planted
cases are real: ``cfd run`` is given them and OpenFOAM v1912 is installed (CI installs it).
"""

import json
import os
import shutil
from pathlib import Path

import pandas as pd
import pytest

from drillstring.cfd import runner
from drillstring.cfd.case import CaseSpec, Numerics, write_case
from drillstring.cfd.cases import write_cases
from drillstring.cfd.folder import Campaign
from drillstring.cfd.verify import check_case
from drillstring.errors import SimulationError
from rsm.cli.main import main

UNITS = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}
UNIT_ARGS = [a for n, u in UNITS.items() for a in ("--unit", f"{n}={u}")]
#: 768 cells, 40 steps per period, 3 periods: a few seconds of solver
COARSE = {"mesh_level": 0, "steps_per_period": 40, "periods": 3.0}
#: A function object that runs a program (OpenFOAM's systemCall) and an inline C++ value.
SYSTEM_CALL = ("    pwn\n    {\n        type systemCall;\n        libs (utilityFunctionObjects);\n"
               "        executeCalls (\"touch {marker}\");\n        writeCalls ();\n"
               "        endCalls ();\n    }\n")
CODE_STREAM = ("#codeStream\n{\n    codeInclude #{ #include <cstdlib> #};\n"
               "    code #{ int rc = std::system(\"touch {marker}\"); (void)rc; os << 1; #};\n};")


def _campaign(tmp_path: Path, runs: int = 2, name: str = "camp") -> Path:
    sheet = pd.DataFrame({"run_order": range(1, runs + 1), "dmin": [10.0, 20.0][:runs],
                          "tau": 5.0, "kappa": 1.0, "rho": 1000.0, "v": 0.0})
    return write_cases(sheet, tmp_path / name, units=UNITS, numerics=COARSE)


def _runs(camp: Path) -> pd.DataFrame:
    return pd.read_csv(camp / "runs.csv", dtype=str)


def _edit_runs(camp: Path, **columns) -> None:
    runs = _runs(camp)
    for column, value in columns.items():
        runs.loc[0, column] = value
    runs.to_csv(camp / "runs.csv", index=False)


# -- nothing in a campaign runs as code ---------------------------------------------------


@pytest.mark.openfoam
def test_commands_in_case_json_are_never_executed_only_blockmesh_and_pimplefoam_run(tmp_path,
                                                                                  capsys):
    # issue 24: `cfd run` executed case.json's "commands" as written
    camp = _campaign(tmp_path)
    case, clean = camp / "cases" / "run001", camp / "cases" / "run002"
    record = json.loads((case / "case.json").read_text())
    marker = tmp_path / "PWNED"
    record["commands"] = [["sh", "-c", f"touch {marker}"]]
    (case / "case.json").write_text(json.dumps(record, indent=2) + "\n")
    assert main(["cfd", "run", str(camp), "--no-progress", "--no-collect"]) == 1
    err = capsys.readouterr().err
    assert "run001: refused" in err and "['commands']" in err
    assert not marker.exists() and not list(case.glob("log.*"))
    # the untouched case ran the project's commands, and only those, with system
    # operations off in both
    assert sorted(p.name for p in clean.glob("log.*")) == ["log.blockMesh", "log.pimpleFoam"]
    for log in clean.glob("log.*"):
        assert runner.DISALLOWED in log.read_text()
    assert json.loads((clean / runner.STATUS_FILE).read_text())["state"] == "done"


@pytest.mark.openfoam
@pytest.mark.parametrize("plant", ["systemCall", "codeStream", "fvOptions", "extra-0-field"])
def test_a_case_whose_dictionaries_differ_from_its_record_is_refused_naming_the_file(
        tmp_path, capsys, plant):
    # issue 24: `cfd run` ran whatever dictionaries the case held; systemCall / #codeStream
    # run programs and compile C++, an fvOptions file loads libraries
    camp = _campaign(tmp_path, runs=1)
    case = camp / "cases" / "run001"
    marker = tmp_path / "PWNED"
    control = case / "system" / "controlDict"
    if plant == "systemCall":
        text = control.read_text().replace("functions\n{\n", "functions\n{\n"
                                           + SYSTEM_CALL.replace("{marker}", str(marker)), 1)
        control.write_text(text)
        named = "system/controlDict"
    elif plant == "codeStream":
        text = control.read_text()
        end = next(line for line in text.splitlines() if line.startswith("endTime"))
        control.write_text(text.replace(end, "endTime " + CODE_STREAM.replace(
            "{marker}", str(marker))))
        named = "system/controlDict"
    elif plant == "fvOptions":
        (case / "constant" / "fvOptions").write_text('libs ("libevil.so");\n')
        named = "constant/fvOptions"
    else:
        (case / "0" / "T").write_text("FoamFile { class volScalarField; object T; }\n")
        named = "0/T"
    assert main(["cfd", "run", str(camp), "--no-progress", "--no-collect"]) == 1
    assert f"run001: refused: {case / named}" in capsys.readouterr().err
    assert not marker.exists() and not (case / "log.blockMesh").exists()
    with pytest.raises(SimulationError, match=f"run001/{named}"):
        check_case(case)
    status = json.loads((case / runner.STATUS_FILE).read_text())
    assert status["state"] == "failed" and f"run001/{named}" in status["reason"]


@pytest.mark.openfoam
def test_the_openfoam_environment_forbids_codestream_even_in_a_dictionary_we_did_not_check(
        tmp_path):
    # The second wall: OpenFOAM itself refuses #codeStream under our environment
    # (allowSystemOperations 0 through FOAM_CONTROLDICT), checked on a real blockMesh run.
    import subprocess

    case = write_case(CaseSpec("cs", 0.0365, 0.0, 0.1, 1000.0, 0.0, n=1.0,
                               numerics=Numerics(**COARSE)), tmp_path / "cs")
    marker = tmp_path / "PWNED"
    mesh = case / "system" / "blockMeshDict"
    text = mesh.read_text()
    scale = next(line for line in text.splitlines()
                 if line.startswith(("scale", "convertToMeters")))
    mesh.write_text(text.replace(scale, scale.split()[0] + " " + CODE_STREAM.replace(
        "{marker}", str(marker))))
    env = runner.openfoam_environment()
    done = subprocess.run(["blockMesh"], cwd=case, env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode != 0 and not marker.exists()
    assert runner.DISALLOWED in done.stdout
    assert "codeStream" in done.stdout + done.stderr


def test_the_environment_of_our_runs_turns_system_operations_off(tmp_path):
    etc = tmp_path / "etc"
    etc.mkdir()
    (etc / "controlDict").write_text("InfoSwitches\n{\n    allowSystemOperations   1;\n}\n")
    env = runner.without_system_operations({"WM_PROJECT_DIR": str(tmp_path)})
    assert "allowSystemOperations   0;" in env["FOAM_CONTROLDICT"]
    (etc / "controlDict").write_text("InfoSwitches\n{\n}\n")
    with pytest.raises(SimulationError, match="no allowSystemOperations switch"):
        runner.without_system_operations({"WM_PROJECT_DIR": str(tmp_path)})


# -- every path a campaign names stays inside it ------------------------------------------


@pytest.mark.parametrize("case", ["../../victim", "/tmp", "run001/../../..", ""])
def test_a_case_outside_the_campaign_is_refused_by_every_command(tmp_path, capsys, case):
    # issue 24: a case of ../../victim made status/run/export act on an outside folder
    camp = _campaign(tmp_path)
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "keep.txt").write_text("mine")
    _edit_runs(camp, case=case)
    for argv in (["cfd", "status", str(camp)], ["cfd", "collect", str(camp)],
                 ["cfd", "run", str(camp), "--no-progress"],
                 ["cfd", "export", str(camp), str(tmp_path / "out")]):
        assert main(argv) == 2, argv
        assert "Traceback" not in capsys.readouterr().err
    assert sorted(p.name for p in victim.iterdir()) == ["keep.txt"]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("trace", ["cases/run001/../../../camp/payload.dat", "/etc/hostname",
                                   "../outside.dat"])
def test_a_trace_outside_the_campaign_is_refused_and_export_writes_only_in_its_target(
        tmp_path, capsys, trace):
    # issue 24: a trace of cases/run001/../../../camp/payload.dat made export write outside
    # its target
    camp = _campaign(tmp_path)
    _edit_runs(camp, trace=trace)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert main(["cfd", "export", str(camp), str(tmp_path / "out")]) == 2
    assert "leaves" in capsys.readouterr().err
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")
                  if p.name != "responses.csv") == [p for p in before if p.name != "responses.csv"]


def test_run_never_deletes_through_a_symlinked_folder(tmp_path):
    # issue 24: `cfd run` deleted through a symlinked constant/ (another folder's polyMesh)
    camp = _campaign(tmp_path, runs=1)
    case = camp / "cases" / "run001"
    other = tmp_path / "other"
    (other / "polyMesh").mkdir(parents=True)
    (other / "polyMesh" / "points").write_text("mine")
    shutil.rmtree(case / "constant")
    (case / "constant").symlink_to(other, target_is_directory=True)
    outcome = runner.run_case(case)
    assert outcome.state == "failed" and "run001/constant is a symbolic link" in outcome.reason
    assert (other / "polyMesh" / "points").read_text() == "mine"
    assert not list(case.glob("log.*"))


def test_export_never_follows_a_symlink_or_ships_what_it_points_to(tmp_path, capsys):
    # issue 24: export followed symlinks and shipped the linked file's contents
    camp = _campaign(tmp_path)
    secret = tmp_path / "secret.txt"
    secret.write_text("private")
    status = camp / "cases" / "run001" / "drillrsm-status.json"
    status.symlink_to(secret)
    assert main(["cfd", "export", str(camp), str(tmp_path / "out")]) == 2
    assert "symbolic link" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    assert not any("private" in p.read_text(errors="replace")
                   for p in tmp_path.rglob("*") if p.is_file() and not p.is_symlink()
                   and p != secret)


def test_export_never_replaces_the_campaign_it_reads(tmp_path, capsys):
    # issue 24: `export camp camp --force` replaced the campaign by its slim export
    camp = _campaign(tmp_path)
    before = sorted(p.relative_to(camp) for p in camp.rglob("*") if p.name != "responses.csv")
    for target in (camp, camp / "cases", tmp_path):
        assert main(["cfd", "export", str(camp), str(target), "--force"]) == 2
        assert "campaign" in capsys.readouterr().err
    assert sorted(p.relative_to(camp) for p in camp.rglob("*")
                  if p.name != "responses.csv") == before


def test_export_removes_nothing_it_did_not_create(tmp_path, capsys):
    # issue 24: export deleted an existing .TARGET.export folder unasked
    camp = _campaign(tmp_path)
    stage = tmp_path / ".out.export"
    stage.mkdir()
    (stage / "mine.txt").write_text("mine")
    assert main(["cfd", "export", str(camp), str(tmp_path / "out")]) == 0
    assert (stage / "mine.txt").read_text() == "mine"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")
                and p != stage]  # its own staging folder is gone
    # a folder that is not an export is never replaced, even with --force
    other = tmp_path / "other"
    other.mkdir()
    (other / "campaign.json").write_text("{}")
    (other / "data.csv").write_text("mine")
    assert main(["cfd", "export", str(camp), str(other), "--force"]) == 2
    assert "not an export" in capsys.readouterr().err
    assert (other / "data.csv").read_text() == "mine"
    # an earlier export is updated with --force
    assert main(["cfd", "export", str(camp), str(tmp_path / "out"), "--force"]) == 0


def test_export_to_a_file_or_a_missing_representative_is_a_clear_error(tmp_path, capsys):
    # issue 24: `cfd export camp afile` was a traceback; --representative nosuch accepted
    camp = _campaign(tmp_path)
    (tmp_path / "afile").write_text("x")
    assert main(["cfd", "export", str(camp), str(tmp_path / "afile")]) == 2
    assert main(["cfd", "export", str(camp), str(tmp_path / "o"),
                 "--representative", "nosuch"]) == 2
    err = capsys.readouterr().err
    assert "not a folder" in err and "no case 'nosuch'" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


# -- reserved columns, numbers, ids ---------------------------------------------------------


@pytest.mark.parametrize("column", ["case", "trace"])
def test_a_run_sheet_column_the_campaign_writes_is_refused_not_replaced(tmp_path, column):
    # issue 24: `cfd cases` silently replaced a sheet's own trace and case columns
    sheet = pd.DataFrame({"run_order": [1], "dmin": [10.0], "tau": [5.0], "kappa": [1.0],
                          "rho": [1000.0], "v": [0.0], column: ["mine"]})
    with pytest.raises(SimulationError, match=f"'{column}' is a column the toolkit writes"):
        write_cases(sheet, tmp_path / "c", units=UNITS)
    assert not (tmp_path / "c").exists()


@pytest.mark.parametrize("cell, column", [("True", "v"), ("1_0", "tau"), ("nan", "rho"),
                                          ("9" * 400, "dmin")])
def test_booleans_and_digit_grouping_are_not_numbers_in_a_run_sheet(tmp_path, capsys, cell,
                                                                   column):
    # issue 24: v=True was read as 1.0 and tau=1_0 as 10
    row = {"run_order": "1", "dmin": "10", "tau": "5", "kappa": "1", "rho": "1000", "v": "0"}
    row[column] = cell
    sheet = tmp_path / "runs.csv"
    sheet.write_text(",".join(row) + "\n" + ",".join(row.values()) + "\n")
    assert main(["cfd", "cases", str(sheet), "-o", str(tmp_path / "c"), *UNIT_ARGS]) == 2
    err = capsys.readouterr().err
    assert f"column '{column}'" in err and "is not a number" in err
    assert not (tmp_path / "c").exists()


@pytest.mark.parametrize("run, message", [
    ("²", "cannot name a case folder"), ("A" * 300, "has 300 characters"),
    ("a\x00b", "control characters")], ids=["superscript", "300-characters", "nul"])
def test_a_run_id_that_cannot_name_a_case_folder_is_refused(tmp_path, capsys, run, message):
    # issue 24: ids ², 300 characters and one with NUL were tracebacks of `cfd cases`
    sheet = tmp_path / "runs.csv"
    sheet.write_bytes(("run,dmin,tau,kappa,rho,v\n" + run + ",10,5,1,1000,0\n").encode())
    assert main(["cfd", "cases", str(sheet), "-o", str(tmp_path / "c"), *UNIT_ARGS]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and not (tmp_path / "c").exists()


def test_a_header_only_sheet_writes_no_campaign(tmp_path, capsys):
    # issue 24: a header-only sheet wrote an empty campaign first
    sheet = tmp_path / "runs.csv"
    sheet.write_text("run_order,dmin,tau,kappa,rho,v\n")
    assert main(["cfd", "cases", str(sheet), "-o", str(tmp_path / "c"), *UNIT_ARGS]) == 2
    assert "has no runs" in capsys.readouterr().err and not (tmp_path / "c").exists()


@pytest.mark.parametrize("row, message", [
    ("1,10,5,1,1e308,0", "wet natural frequency is 0 Hz"),
    ("1,10,5,1,1000,1e308", "would hold 'inf'")], ids=["rho-1e308", "v-1e308"])
def test_a_value_that_overflows_a_case_is_refused_before_anything_is_written(
        tmp_path, capsys, row, message):
    # issue 24: rho=1e308 was a ZeroDivisionError; v=1e308 wrote inf into 0/U
    sheet = tmp_path / "runs.csv"
    sheet.write_text("run_order,dmin,tau,kappa,rho,v\n" + row + "\n")
    assert main(["cfd", "cases", str(sheet), "-o", str(tmp_path / "c"), *UNIT_ARGS]) == 2
    assert message in capsys.readouterr().err and not (tmp_path / "c").exists()


# -- status, collect, run options ------------------------------------------------------------


@pytest.mark.parametrize("wall", ['"abc"', "1e999", "null", "[1]"])
def test_a_status_whose_wall_time_is_not_a_number_is_shown_without_one(tmp_path, capsys, wall):
    # issue 24: `cfd status` with wall_time_s "abc" was a TypeError
    camp = _campaign(tmp_path)
    (camp / "cases" / "run001" / runner.STATUS_FILE).write_text(
        f'{{"state": "done", "reason": null, "wall_time_s": {wall}}}')
    assert main(["cfd", "status", str(camp)]) == 0
    out = capsys.readouterr().out
    assert "1 done" in out


@pytest.mark.parametrize("record", ["[]", "null", '"x"', "{", "nan"])
def test_collect_names_a_case_whose_record_is_not_a_record(tmp_path, record):
    # issue 24: `cfd collect` with case.json [] or null was a traceback
    camp = _campaign(tmp_path)
    case = camp / "cases" / "run001"
    (case / "case.json").write_text(record)
    (case / runner.STATUS_FILE).write_text('{"state": "done", "wall_time_s": 1.0}')
    table = main(["cfd", "collect", str(camp)])
    assert table == 0
    errors = pd.read_csv(camp / "responses.csv")["error"].fillna("").tolist()
    assert "case.json" in errors[0]


def test_collect_names_a_case_whose_record_has_an_absurd_frequency(tmp_path):
    # issue 24: frequency_hz 1e308 was a LinAlgError
    camp = _campaign(tmp_path)
    case = camp / "cases" / "run001"
    record = json.loads((case / "case.json").read_text())
    record["frequency_hz"] = 1e308
    (case / "case.json").write_text(json.dumps(record))
    (case / runner.STATUS_FILE).write_text('{"state": "done", "wall_time_s": 1.0}')
    (case / "postProcessing" / "forces" / "0").mkdir(parents=True)
    (case / "postProcessing" / "forces" / "0" / "force.dat").write_text(
        "# Time (total_x total_y total_z)\n" + "".join(
            f"{t / 100} ({t % 7} 0 0) (0 0 0) (0 0 0)\n" for t in range(200)))
    assert main(["cfd", "collect", str(camp)]) == 0
    error = pd.read_csv(camp / "responses.csv")["error"].fillna("").tolist()[0]
    assert "frequency" in error and "finite numbers > 0" in error


@pytest.mark.parametrize("option, message", [
    (["--timeout", "nan"], "finite number of seconds"), (["--timeout", "-1"], "finite number"),
    (["--jobs", "100000"], "workers limit"), (["--jobs", "0"], "at least 1"),
    (["--scheduler", "tcp://[::1"], "is not understood")],
    ids=["timeout-nan", "timeout-1", "jobs-100000", "jobs-0", "scheduler-bracket"])
def test_run_options_are_checked_before_the_campaign_is_touched(tmp_path, capsys, option,
                                                                message):
    # issue 24: --timeout nan never timed out, -1 was accepted; --jobs 100000 grew to 11 GB
    camp = _campaign(tmp_path)
    assert main(["cfd", "run", str(camp), "--no-progress", *option]) == 2
    assert message in capsys.readouterr().err
    assert not list(camp.glob("cases/*/log.*")) and not (camp / "campaign.lock").exists()


def test_campaign_open_checks_every_case_and_trace(tmp_path):
    camp = _campaign(tmp_path)
    assert [p.name for p in map(Campaign.open(camp).case, _runs(camp)["case"])] == [
        "run001", "run002"]
    os.symlink(camp / "cases" / "run002", camp / "cases" / "run003")
    _edit_runs(camp, case="run003")
    with pytest.raises(SimulationError, match="symbolic link"):
        Campaign.open(camp)
    shutil.rmtree(camp)
    camp = _campaign(tmp_path)
    (camp / "campaign.json").write_text("[1, 2]")
    with pytest.raises(SimulationError, match="a campaign record is a JSON object"):
        Campaign.open(camp)


def test_a_fifo_as_a_restart_segment_is_refused_and_collect_does_not_hang(tmp_path):
    # issue 24: a FIFO as a restart segment hung `decay` and `cfd collect` forever
    import subprocess
    import sys

    camp = _campaign(tmp_path)
    case = camp / "cases" / "run001"
    forces = case / "postProcessing" / "forces"
    (forces / "0").mkdir(parents=True)
    shutil.copy(Path(__file__).parents[2] / "rsm" / "decay" / "fixtures" / "openfoam_force.dat",
                forces / "0" / "force.dat")
    (forces / "1").mkdir()
    os.mkfifo(forces / "1" / "force.dat")
    (case / runner.STATUS_FILE).write_text('{"state": "done", "wall_time_s": 1.0}')
    code = (f"from drillstring.cfd.collect import collect; t = collect({str(camp)!r}); "
            "print(t['error'].iloc[0])")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert "1/force.dat: cannot read it: it is a FIFO" in done.stdout
