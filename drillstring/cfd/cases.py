"""Run sheet → one OpenFOAM case per run, written as a campaign folder.

The run sheet is read by :class:`rsm.design.RunSheet`: the factors' units come from its
``.design.json`` (a design made with ``--factor dmin:0:0.0365:m`` is in metres) or are
declared by the caller, and every value reaches the :class:`~drillstring.cfd.case.CaseSpec`
in SI (:data:`SPEC_UNITS`), so no unit is assumed.

Examples
--------
>>> import pandas as pd
>>> from rsm.design.runsheet import RunSheet
>>> sheet = RunSheet.from_frame(
...     pd.DataFrame({"run_order": [1, 2], "dmin": [0.0, 36.5], "tau": [10.0, 0.0],
...                   "kappa": [2.0, 0.0], "rho": [1500.0, 800.0], "v": [0.0, 1.5]}),
...     units={"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"})
>>> [(s.run_id, s.d_min_m) for s in case_specs(sheet)]
[('run001', 0.0), ('run002', 0.0365)]
>>> numerics_from({"periods": "3", "mesh_level": "0", "consistent": "True"}).periods
3.0
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

import pandas as pd

from drillstring.cfd.case import CAMPAIGN_METHODS, CaseSpec, Numerics
from drillstring.cfd.folder import (
    CAMPAIGN_FILE,
    CASES,
    FACTORS,
    FORMAT,
    RUNS_FILE,
    Campaign,
    case_name,
)
from drillstring.cfd.section import Section, paper_pipe_unit
from drillstring.errors import SimulationError
from rsm.design.runsheet import RunSheet
from rsm.errors import RsmError

#: The factors a case needs (:data:`~drillstring.cfd.folder.FACTORS`) and the SI unit the case
#: spec takes each in.
SPEC_UNITS = dict(zip(FACTORS, ("m", "Pa", "Pa*s^n", "kg/m^3", "m/s"), strict=True))
#: Columns the campaign's run sheet gets from this stage (a user's column of that name is
#: refused, not overwritten).
RESERVED = ("case", "trace")


def read_runs(runs: RunSheet | pd.DataFrame | str | os.PathLike, *,
              units: Mapping[str, str] | None = None,
              run_column: str | None = None) -> RunSheet:
    """The run sheet, with the five factors present and their units known.

    A refused sheet raises :class:`~drillstring.SimulationError` naming the file, the row
    and the column, and for a unit neither the ``.design.json`` nor ``units`` gives, how
    to declare it.
    """
    fix = "rename it (the campaign writes its case folder and trace file there)"
    try:
        if isinstance(runs, RunSheet):
            sheet = RunSheet.from_frame(runs.frame, units=units, run_column=runs.id_column,
                                        where=runs.where, reserved=RESERVED, reserved_fix=fix,
                                        recorded=runs.units)
        elif isinstance(runs, pd.DataFrame):
            sheet = RunSheet.from_frame(runs, units=units, run_column=run_column,
                                        reserved=RESERVED, reserved_fix=fix)
        else:
            sheet = RunSheet.read(runs, units=units, run_column=run_column, reserved=RESERVED,
                                  reserved_fix=fix)
        sheet.require(SPEC_UNITS)
        for name, unit in SPEC_UNITS.items():
            sheet.values(name, unit)  # every value a finite number in a convertible unit
    except RsmError as exc:
        raise SimulationError(str(exc)) from None
    return sheet


def case_specs(sheet: RunSheet, *, method: str = "forced", numerics: Numerics | None = None,
               section: Section | None = None) -> list[CaseSpec]:
    """One :class:`CaseSpec` per run, its factors converted to SI; a bad run is named."""
    section = section or paper_pipe_unit()
    numerics = numerics or Numerics()
    return _per_run(sheet, lambda name, d, tau, kappa, rho, v: CaseSpec(
        name, d, tau, kappa, rho, v, section=section, method=method, numerics=numerics))


def _per_run(sheet: RunSheet, make: Callable[..., Any]) -> list:
    """``make(case name, d_min, tau, kappa, rho, v)`` for every run, the factors in SI
    (:data:`SPEC_UNITS`); a run that ``make`` refuses is named by row, line and run id."""
    try:
        si = {name: sheet.values(name, unit) for name, unit in SPEC_UNITS.items()}
    except RsmError as exc:
        raise SimulationError(str(exc)) from None
    specs = []
    for i, run in enumerate(sheet.ids):
        try:
            specs.append(make(case_name(run), *(float(si[f][i]) for f in SPEC_UNITS)))
        except SimulationError as exc:
            raise SimulationError(f"{sheet.where}, row {i + 1} (line {i + 2}, run {run}): {exc}") \
                from None
    return specs


def numerics_from(options: Mapping[str, Any] | None = None) -> Numerics:
    """:class:`~drillstring.cfd.case.Numerics` with ``options`` (field name → value) applied.

    >>> numerics_from({"nope": 1})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    drillstring.errors.SimulationError: numerics option 'nope' is unknown; ...
    """
    types = {f.name: f.type for f in fields(Numerics)}
    kw = {}
    for name, value in (options or {}).items():
        if name not in types:
            raise SimulationError(f"numerics option {name!r} is unknown; choose from "
                                  f"{sorted(types)}")
        kind = str(types[name])
        try:
            if isinstance(value, str) and kind.startswith("bool"):
                value = {"true": True, "yes": True, "1": True, "false": False, "no": False,
                         "0": False}[value.lower()]
            elif isinstance(value, str) and "str" not in kind:
                value = None if value.lower() == "none" else (
                    int(value) if kind.startswith("int") else float(value))
        except (ValueError, KeyError):
            raise SimulationError(f"numerics option {name}={value!r}: not a "
                                  f"{'yes/no value' if kind.startswith('bool') else 'number'}") \
                from None
        kw[name] = value
    return Numerics(**kw)


def unit_specs(sheet: RunSheet, numerics: Numerics | None = None) -> list:
    """One :class:`~drillstring.cfd.resonance.UnitSpec` per run (the paper's pipe unit); a
    bad run is named."""
    from drillstring.cfd.resonance import UnitSpec

    numerics = numerics or Numerics()
    return _per_run(sheet, lambda name, d, tau, kappa, rho, v: UnitSpec(
        name, 1e3 * d, tau, kappa, rho, v, numerics=numerics))


def _trace(spec, method: str) -> str:
    from drillstring.cfd.resonance import UNIT_FILE

    if method == "unit":
        return f"{CASES}/{spec.run_id}/{UNIT_FILE}"
    outputs = spec.record()["outputs"]
    return f"{CASES}/{spec.run_id}/{outputs['force' if method == 'forced' else 'state']}"


def campaign_sheet(sheet: RunSheet, specs: list, method: str) -> RunSheet:
    """The campaign's run sheet: run, case, the factors as given, the rest, trace."""
    frame = sheet.frame
    factors = list(SPEC_UNITS)
    rest = [c for c in frame.columns if c not in factors and c != sheet.id_column]
    table = pd.DataFrame({"run": sheet.ids, "case": [s.run_id for s in specs]})
    for name in factors:
        table[name] = [float(v) for v in frame[name]]
    for name in rest:
        table[name] = frame[name].to_numpy()
    table["trace"] = [_trace(spec, method) for spec in specs]
    return RunSheet(table, "run", {n: sheet.units[n] for n in factors}, sheet.where)


def write_cases(
    runs: RunSheet | pd.DataFrame | str | os.PathLike,
    out: str | os.PathLike,
    *,
    method: str = "forced",
    numerics: Mapping[str, Any] | None = None,
    units: Mapping[str, str] | None = None,
    force: bool = False,
    update: bool = False,
    run_column: str | None = None,
    progress: bool = False,
) -> Path:
    """Write a campaign folder: one OpenFOAM case per run of ``runs`` (a run sheet).

    ``units`` declares factor units the sheet's ``.design.json`` does not give. Every case
    is built (and so checked) before anything is written; an existing non-empty ``out`` is
    refused unless ``force`` (then replaced). ``update`` rewrites, in an existing campaign
    of the same run sheet, method and numerics, only the cases that are not done (e.g.
    after the case generator was fixed); done cases and their results stay. Returns ``out``.
    """
    from tqdm.auto import tqdm

    from drillstring.cfd.case import case_files, check_finite, write_case_files
    from drillstring.cfd.resonance import UNIT_FILE, unit_record_text, write_unit

    if method not in CAMPAIGN_METHODS:
        raise SimulationError(f"method {method!r}: choose one of {CAMPAIGN_METHODS}")
    sheet = read_runs(runs, units=units, run_column=run_column)
    if not len(sheet):
        raise SimulationError(f"{sheet.where}: the run sheet has no runs (a header only); "
                              "nothing to write")
    num = numerics_from(numerics)
    section = paper_pipe_unit()
    specs = (unit_specs(sheet, num) if method == "unit"
             else case_specs(sheet, method=method, numerics=num, section=section))
    table = campaign_sheet(sheet, specs, method)
    out = Path(out)
    # every case (or unit run's record) is built and checked before any is written
    files_of = [{UNIT_FILE: unit_record_text(spec)} if method == "unit" else case_files(spec)
                for spec in specs]
    for spec, files in zip(specs, files_of, strict=True):
        check_finite(files, out / CASES / spec.run_id)
    if update:
        return _update(out, table, specs, method, num, section)
    if out.is_symlink():
        raise SimulationError(f"{out} is a symbolic link; give the campaign folder itself")
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        if not force:
            raise SimulationError(f"{out} exists and is not empty; pass --force to replace it "
                                  "or choose another -o folder")
        if out.is_dir() and not (out / CAMPAIGN_FILE).is_file():
            raise SimulationError(f"{out} holds no {CAMPAIGN_FILE}: not a campaign written by "
                                  "drillrsm; refusing to replace it even with --force")
        shutil.rmtree(out) if out.is_dir() else out.unlink()
    from rsm.fileio import make_output_folder, write_text_atomic

    make_output_folder(out, "campaign folder", error=SimulationError)
    make_output_folder(out / CASES, "cases folder", error=SimulationError)

    for spec, files in tqdm(zip(specs, files_of, strict=True), total=len(specs),
                            desc="cfd cases", unit="case", disable=not progress,
                            file=sys.stderr):
        if method == "unit":
            write_unit(spec, out / CASES / spec.run_id)
        else:
            write_case_files(files, out / CASES / spec.run_id)
    table.write(out / RUNS_FILE, force=True)
    write_text_atomic(out / CAMPAIGN_FILE,
                      json.dumps(campaign_record(table, method, num, section, sheet.where),
                                 indent=2) + "\n")
    return out


def campaign_record(table: RunSheet, method: str, numerics: Numerics, section: Section,
                    where: str) -> dict:
    """``campaign.json``: what the campaign is, in the settings it was written with."""
    from drillstring.cfd.collect import RESPONSE_UNITS
    from drillstring.cfd.unit import PipeUnitModel
    from drillstring.cfd.units import UNIT_COLUMNS
    from rsm.version import __version__

    geometry = ({"unit": asdict(PipeUnitModel())} if method == "unit"
                else {"section": asdict(section)})
    responses = UNIT_COLUMNS if method == "unit" else RESPONSE_UNITS
    return {"format": FORMAT, "method": method, "numerics": asdict(numerics), **geometry,
            "n_cases": len(table),
            "units": {**dict(table.units), **responses}, "run_sheet": Path(where).name,
            "drillrsm_version": __version__,
            "written": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def _update(out: Path, table: RunSheet, specs: list[CaseSpec], method: str, num: Numerics,
            section: Section) -> Path:
    from drillstring.cfd.case import write_case
    from drillstring.cfd.resonance import write_unit

    camp = Campaign.open(out)
    geometry = campaign_record(table, method, num, section, "")
    same = (camp.record.get("method") == method
            and camp.record.get("numerics") == json.loads(json.dumps(asdict(num)))
            and all(camp.record.get(k) == json.loads(json.dumps(geometry[k]))
                    for k in ("section", "unit") if k in geometry)
            and camp.runs["run"].tolist() == table.ids)
    if not same:
        raise SimulationError(f"{out}: --update needs the campaign's own run sheet, method "
                              f"({camp.record.get('method')}), numerics and section; write a new "
                              "campaign for other settings")
    status = camp.status().set_index("case")
    for spec in specs:
        if status.loc[spec.run_id, "state"] not in ("done", "running"):
            if method == "unit":   # its finished sub-cases stay and are reused
                write_unit(spec, out / CASES / spec.run_id, force=True)
            else:
                write_case(spec, out / CASES / spec.run_id, force=True)
    return out
