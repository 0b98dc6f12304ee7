"""Collection: the campaign's finished histories → one responses table.

Forced runs: the force history of each done case through
:func:`drillstring.cfd.forced.analyze_forced_file` (added mass and damping, hence ζ and
f_n); free decays: the motion histories through :func:`rsm.decay.batch`. One row per run
of the run sheet, in its order; a run not done keeps its row with NaN ζ, a case that
cannot be analysed says why in ``error``.

Examples
--------
>>> RESPONSE_UNITS["zeta"], RESPONSE_UNITS["damping"]
('1 (fraction of critical)', 'N·s/m^2')
"""

from __future__ import annotations

import math
import os

import pandas as pd

from drillstring.cfd.folder import FACTORS, RESPONSES_FILE, Campaign, case_record
from drillstring.errors import SimulationError
from rsm.errors import RsmError

#: Units of the columns the collection adds to the run sheet's.
RESPONSE_UNITS = {"dmin_simulated": "mm", "zeta": "1 (fraction of critical)",
                  "zeta_percent": "%", "f_n": "Hz", "wall_s": "s", "added_mass": "kg/m",
                  "damping": "N·s/m^2", "c_m": "1", "c_v": "1", "frequency": "Hz (forcing)",
                  "residual": "1"}


def collect(folder: str | os.PathLike, *, write: bool = True, force: bool = True,
            progress: bool = False) -> pd.DataFrame:
    """The responses table of the campaign's done cases (one row per run).

    Columns: run, case, the run sheet's factors (in the sheet's units, recorded in
    ``attrs["units"]``), ``dmin_simulated`` (mm, the gap the mesh has), ``zeta``
    (fraction), ``zeta_percent``, ``f_n`` (Hz), ``method``, ``flags``, ``state``,
    ``wall_s``, ``error``, ``trace`` (relative to the campaign folder), and for forced
    runs the added mass, damping, C_m, C_v, fit residual and forcing frequency. With
    ``write`` the table goes to ``responses.csv``.
    """
    camp = Campaign.open(folder)
    status = camp.status().set_index("run")
    method = camp.record.get("method", "forced")
    if method == "unit":
        return _unit_table(camp, write, force)
    done = [r for r in camp.runs["run"] if status.loc[r, "state"] == "done"]
    if method == "free-decay":
        rows = _decay_rows(camp, done, progress)
    else:
        rows = {r: _forced_row(camp, r) for r in done}
    runs = camp.runs.set_index("run")
    out = []
    for run, name in zip(camp.runs["run"], camp.runs["case"], strict=True):
        rec = case_record(camp.case(name))
        st = status.loc[run]
        row = {"run": run, "case": name, **{c: runs.loc[run, c] for c in FACTORS},
               "dmin_simulated": rec.get("d_min_simulated_mm", math.nan),
               "zeta": math.nan, "zeta_percent": math.nan, "f_n": math.nan, "method": method,
               "flags": "", "state": st["state"], "wall_s": st["wall_s"], "error": st["error"],
               "trace": ""}
        row.update(rows.get(run, {}))
        out.append(row)
    table = pd.DataFrame(out)
    table.attrs["units"] = {**dict(camp.sheet.units), **RESPONSE_UNITS}
    if write:
        from rsm.fileio import write_text_atomic

        write_text_atomic(camp.path / RESPONSES_FILE, table.to_csv(index=False), force=force)
    return table


def _unit_table(camp: Campaign, write: bool, force: bool) -> pd.DataFrame:
    """A unit campaign's responses (:func:`drillstring.cfd.units.unit_responses`), with each
    run's quality state: done / suspect / failed / running / pending."""
    from drillstring.cfd.units import UNIT_COLUMNS, unit_responses

    table = unit_responses(camp.path, camp.runs, FACTORS)
    live = camp.status().set_index("case")["state"]
    running = table["state"].eq("pending") & table["case"].map(live).eq("running")
    table.loc[running, "state"] = "running"
    table.insert(table.columns.get_loc("state"), "method", "unit")
    table.attrs["units"] = {**dict(camp.sheet.units), **UNIT_COLUMNS}
    if write:
        from rsm.fileio import write_text_atomic

        write_text_atomic(camp.path / RESPONSES_FILE, table.to_csv(index=False), force=force)
    return table


def _decay_rows(camp: Campaign, runs: list[str], progress: bool) -> dict[str, dict]:
    from rsm.decay.batching import batch
    from rsm.decay.readers.openfoam import history_file

    cases = camp.runs.set_index("run")["case"]
    paths = {}
    for run in runs:
        case = camp.case(cases[run])
        try:
            paths[run] = history_file(case)
        except Exception:  # noqa: BLE001 - a done case without a trace: batch reports it
            paths[run] = case
    if not paths:
        return {}
    table = batch(paths, progress=progress)
    out = {}
    for row in table.itertuples(index=False):
        rel = os.path.relpath(row.path, camp.path)
        out[row.run] = {"zeta": row.zeta, "zeta_percent": row.zeta_percent, "f_n": row.f_n,
                        "flags": row.flags, "trace": rel,
                        **({"error": row.error} if row.error else {})}
    return out


def _forced_row(camp: Campaign, run: str) -> dict:
    """ζ and f_n of a forced case from its force history and case.json."""
    from drillstring.cfd.forced import analyze_forced_file
    from drillstring.cfd.section import Section

    case = camp.case(camp.runs.set_index("run").loc[run, "case"])
    rec = case_record(case)
    try:
        trace = case / rec["outputs"]["force"]
        res = analyze_forced_file(trace, amplitude=rec["motion"]["amplitude_m"],
                                  frequency=rec["frequency_hz"], section=Section(**rec["section"]),
                                  density=rec["factors"]["rho_kg_m3"])
    except (SimulationError, RsmError) as exc:  # one bad case: its row says why
        return {"error": str(exc)}
    except (KeyError, TypeError) as exc:
        return {"error": f"{case}/case.json lacks or mistypes {exc}; rewrite the case"}
    row = res.to_dict()
    keep = ("zeta", "zeta_percent", "f_n", "flags", "added_mass", "damping", "c_m", "c_v",
            "residual", "frequency")
    return {**{k: row[k] for k in keep}, "trace": os.path.relpath(trace, camp.path)}
