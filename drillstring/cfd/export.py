"""Export and provenance: what a shipped campaign keeps, and a README of what was measured.

:func:`export` copies the records and histories a campaign needs to be analysed again
(and one case's complete dictionaries, to be rerun by hand); :func:`provenance` writes
its README from the folder's records only: versions, settings, cell counts, wall
times, the machine's core count, what failed and why, the command that regenerates it.

Examples
--------
>>> provenance("/no/such/campaign")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
drillstring.errors.SimulationError: /no/such/campaign: not a campaign folder ...
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pandas as pd

from drillstring.cfd.case import FORCE_FILE
from drillstring.cfd.collect import collect
from drillstring.cfd.folder import (
    CAMPAIGN_FILE,
    CASES,
    FACTORS,
    RESPONSES_FILE,
    RUNS_FILE,
    Campaign,
    case_record,
    read_status,
)
from drillstring.cfd.resonance import UNIT_FILE
from drillstring.errors import SimulationError

#: what :func:`export` keeps of every case (relative to the case folder)
KEEP = ("case.json", "drillrsm-status.json")
#: and of the representative case: the dictionaries a user opens or reruns by hand
DICTIONARIES = ("system", "constant", "0", "Allrun")
#: settings the validation study of drillstring/docs/cfd.md ("Validation") ran:
#: method, mesh level, steps per period
VALIDATED = {("forced", 0, 100)}


def export(folder: str | os.PathLike, target: str | os.PathLike, *, force: bool = False,
           representative: str | None = None) -> Path:
    """Copy what a shipped campaign needs into ``target``: the campaign record, run sheet
    (with its units record), responses, and per case its case.json, status and — once the
    case has finished (done or failed) — its trace (the history file of ``runs.csv``'s
    ``trace`` column, restart segments included); the complete dictionaries of one
    ``representative`` case (default: the first). Every other case's dictionaries are
    regenerated from its case.json by :func:`drillstring.cfd.cases.write_cases`. Of a unit
    campaign each run keeps its unit.json and the sub-cases its readings come from, with the
    last :data:`EXPORT_PERIODS` periods of their force histories (:func:`_export_unit`).
    """
    from rsm.design.runsheet import record_path

    camp = Campaign.open(folder)
    target = Path(target)
    if target.exists() and any(target.iterdir()):
        if not force:
            raise SimulationError(f"{target} exists and is not empty; pass --force to update it")
        if not (target / CAMPAIGN_FILE).is_file():
            raise SimulationError(f"{target} holds no {CAMPAIGN_FILE}: refusing to replace it")
    collect(camp.path)
    representative = representative or camp.runs["case"].iloc[0]
    stage = target.with_name(f".{target.name}.export")
    shutil.rmtree(stage, ignore_errors=True)
    for name in (CAMPAIGN_FILE, RUNS_FILE, record_path(RUNS_FILE).name, RESPONSES_FILE):
        _copy(camp.path / name, stage / name)
    finished = set(camp.status().query("state in ('done', 'failed')")["case"])
    unit = camp.record.get("method") == "unit"
    for name, trace in zip(camp.runs["case"], camp.runs["trace"], strict=True):
        src, dst = camp.case(name), stage / CASES / name
        if unit:   # the unit's record, and the sub-cases its readings come from
            _export_unit(src, dst, dictionaries=name == representative)
            continue
        history = camp.path / trace
        for rel in KEEP:
            _copy(src / rel, dst / rel)
        if name in finished and history.is_file():  # not a running case's
            from rsm.decay.readers.openfoam import segments

            for seg in segments(history):
                _copy(seg, dst / seg.relative_to(src))
        if name == representative:
            for rel in DICTIONARIES:
                _copy(src / rel, dst / rel, skip=("polyMesh",))
    from rsm.fileio import write_text_atomic

    write_text_atomic(stage / "README.md", provenance(stage, representative))
    if target.exists():
        shutil.rmtree(target)
    stage.rename(target)
    return target


def _listed(values: set, missing: str = "not recorded") -> str:
    known = sorted(str(v) for v in values if v not in (None, ""))
    return ", ".join(known) if known else missing


def regenerate_command(record: dict) -> str:
    """The ``drillrsm cfd campaign`` command line of a campaign's method and numerics.

    >>> regenerate_command({"method": "forced", "numerics": {"periods": 3.0, "dt_s": None}})
    'drillrsm cfd campaign --jobs 2 --method forced --numerics periods=3.0'
    """
    numerics = record.get("numerics", {})
    return (f"drillrsm cfd campaign --jobs 2 --method {record.get('method')}"
            + "".join(f" --numerics {k}={v}" for k, v in numerics.items() if v is not None))


def provenance(folder: str | os.PathLike, representative: str | None = None) -> str:
    """README of an exported campaign: what was run, how, at what measured cost, what failed,
    how to regenerate — every number read from the folder's records."""
    camp = Campaign.open(folder)
    if camp.record.get("method") == "unit":
        return unit_provenance(camp, representative)
    status = camp.status()
    rec, num = camp.record, camp.record.get("numerics", {})
    counts = status["state"].value_counts()
    done, failed = status[status["state"] == "done"], status[status["state"] == "failed"]
    representative = representative or camp.runs["case"].iloc[0]
    case = case_record(camp.case(representative))
    finished = pd.concat([done, failed])["case"]
    statuses = [read_status(camp.case(c)) for c in finished]
    cells = {case_record(camp.case(c)).get("mesh", {}).get("n_cells") for c in camp.runs["case"]}
    section, wall = rec.get("section", {}), done["wall_s"]
    units = camp.sheet.units
    factors = ", ".join(f"{c} {units.get(c, '(unit not recorded)')}"
                        for c in FACTORS)
    complete = len(done) + len(failed) == len(status)
    lines = [
        "# OpenFOAM campaign — REAL CFD RUNS",
        "",
        f"{len(status)} runs of the run sheet `{rec.get('run_sheet')}` ({factors}), each one "
        "OpenFOAM case of the rigid pipe section on a spring in the fluid-filled annulus "
        "(`drillstring.cfd`). "
        + ", ".join(f"**{counts.get(s, 0)} {s}**" for s in ("done", "failed", "running",
                                                              "pending"))
        + ("." if complete else " — the campaign is INCOMPLETE."),
        "",
        "## Measured",
        f"* OpenFOAM version(s): {_listed({s.get('openfoam_version') for s in statuses})}; "
        f"drillrsm version(s) that ran the cases: "
        f"{_listed({s.get('drillrsm_version') for s in statuses})}; that wrote them: "
        f"{rec.get('drillrsm_version', 'not recorded')}.",
        f"* cores of the machine(s) that ran the cases (os.cpu_count): "
        f"{_listed({s.get('cpu_count') for s in statuses})}; one solver process per case.",
        (f"* solver wall time per done case: median {wall.median():.1f} s, "
         f"{wall.min():.1f}–{wall.max():.1f} s, {wall.sum() / 3600:.2f} h in all "
         f"({len(wall)} cases)." if len(wall) else "* solver wall time: no case done."),
        f"* cells per case: {_listed(cells)}.",
        "",
        "## Settings (campaign.json)",
        f"* method **{rec.get('method')}** (`drillstring.cfd.forced` for forced runs, "
        "`rsm.decay` for free decays), `pimpleFoam`, laminar.",
        "* numerics: " + ", ".join(f"{k} = {v}" for k, v in num.items()) + ".",
        "* section (per metre of pipe, `drillstring.cfd.section.paper_pipe_unit`): "
        + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                    for k, v in section.items()) + ".",
        "* validated settings (drillstring/docs/cfd.md, \"Validation\": method, mesh level, "
        "steps per period): "
        + ("yes" if (rec.get("method"), num.get("mesh_level"), num.get("steps_per_period"))
           in VALIDATED else "no — see the study before trusting these numbers") + ".",
        "",
        "## Files",
        "* `campaign.json` — method, numerics, section, units; `runs.csv` (+ `runs.design.json`,"
        " the factors' units) — run id, case, factors, `trace` (the history the method reads); "
        "`responses.csv` — ζ (fraction), zeta_percent, f_n (Hz), added mass (kg/m), damping "
        "(N·s/m²), C_m, C_v, flags, state, wall time (s) per run.",
        "* `cases/runNNN/case.json` — every setting and derived number of that run (units in "
        "the key names); `drillrsm-status.json` — state, reason, wall time, versions, cells, "
        "cores, the solver log's tail on failure; the force (or motion) history "
        f"`postProcessing/<object>/0/*.dat` as OpenFOAM wrote it (N per slab depth "
        f"{section.get('depth_m')} m).",
        f"* `cases/{representative}/` also keeps its complete dictionaries (`system/`, "
        "`constant/`, `0/`, `Allrun`): a hand-runnable OpenFOAM case. The other cases' "
        "dictionaries are regenerated from their case.json by `drillrsm cfd cases`.",
        "",
        "## Regenerate (needs OpenFOAM v1912)",
        "```bash",
        regenerate_command(rec),
        "```",
        "(writes the cases into `./openfoam-campaign-work/`, runs them resumably — run it again "
        "after an interruption — and exports here). `drillrsm cfd status openfoam-campaign-work` "
        "shows progress.",
    ]
    if len(failed):
        lines += ["", "## Failed runs", "", "| run | " + " | ".join(
            f"{c} {units.get(c, '')}".strip() for c in FACTORS)
            + " | reason |", "|---|---|---|---|---|---|---|"]
        runs = camp.runs.set_index("case")
        for row in failed.itertuples(index=False):
            r = runs.loc[row.case]
            lines.append(f"| {row.run} | {r['dmin']:g} | {r['tau']:g} | {r['kappa']:g} | "
                         f"{r['rho']:g} | {r['v']:g} | {row.error.replace('|', '/')} |")
    if case:
        lines += ["", f"Representative case `{representative}`: d_min {case['factors']['d_min_mm']}"
                  f" mm (simulated {case['d_min_simulated_mm']} mm), law "
                  f"{case.get('rheology', {}).get('law')}, forcing {case['frequency_hz']:.5g} Hz, "
                  f"dt {case['dt_s']:.4g} s, {case['n_steps']} steps."]
    return "\n".join(lines) + "\n"


def unit_provenance(camp: Campaign, representative: str | None = None) -> str:
    """README of an exported unit campaign (method ``unit``): the experiment, the settings,
    the measured cost, done / suspect / failed with every reason, how to regenerate."""
    from drillstring.cfd.collect import collect as responses_of
    from drillstring.cfd.quality import GATES

    table = responses_of(camp.path, write=False)
    rec, num, unit = camp.record, camp.record.get("numerics", {}), camp.record.get("unit", {})
    counts = table["state"].value_counts()
    subs = [read_status(p) for p in camp.path.glob(f"{CASES}/*/it*-*")]
    ended = table[table["state"].isin(("done", "suspect", "failed"))]
    wall = ended["wall_s"].astype(float) if "wall_s" in ended else pd.Series(dtype=float)
    units = camp.sheet.units
    factors = ", ".join(f"{c} {units.get(c, '(unit not recorded)')}" for c in FACTORS)
    finished = table[table["state"].isin(("done", "suspect"))]
    body, joint = unit.get("body", {}), unit.get("joint", {})
    lines = [
        "# OpenFOAM campaign of the pipe unit — REAL CFD RUNS"
        + (f" — PARTIAL ({len(ended)} of {len(table)} runs ended)" if len(ended) < len(table)
           else ""),
        "",
        f"{len(table)} runs of the run sheet `{rec.get('run_sheet')}` ({factors}), each the "
        "paper's experiment on its fixed–fixed pipe unit: the two half pipe bodies and the tool "
        "joint at mid-span, each a 2-D OpenFOAM section in its own annulus at the unit's uniform "
        "eccentricity, forced at the unit's own wet frequency with the paper's 100 N mid-span "
        "impulse amplitude; the clamped–clamped mode integrates them into the unit's free decay "
        "(`drillstring.cfd.resonance`, `drillstring.cfd.unit`). "
        + ", ".join(f"**{counts.get(s, 0)} {s}**" for s in ("done", "suspect", "failed",
                                                              "running", "pending")) + ".",
        "",
        "## Measured",
        f"* OpenFOAM version(s): {_listed({s.get('openfoam_version') for s in subs})}; "
        f"drillrsm version(s): {_listed({s.get('drillrsm_version') for s in subs})}.",
        f"* {len(ended)} units ended ({finished['iterations'].median():.0f} iterations per "
        "finished unit in the median, each two sub-cases and their extensions); solver wall "
        f"time of all of a unit's sub-cases median {wall.median():.0f} s, "
        f"{wall.sum() / 3600:.2f} h in all (`unit.json`)."
        if len(ended) and len(finished) else "* no unit finished yet.",
        (f"* unit ζ (log decrement, done and suspect runs with one): "
         f"{finished['zeta_percent'].min():.3g}–{finished['zeta_percent'].max():.3g} %; f_n "
         f"{finished['f_n'].min():.4g}–{finished['f_n'].max():.4g} Hz; "
         f"{int(finished['zeta'].isna().sum())} overdamped (no log decrement)."
         if len(finished) else "* no unit finished yet."),
        "",
        "## Settings (campaign.json)",
        "* numerics of every sub-case: " + ", ".join(f"{k} = {v}" for k, v in num.items()) + ".",
        f"* unit: body r = {body.get('outer_radius_m')} m (bore {body.get('inner_radius_m')} m, "
        f"{body.get('length_m'):.4g} m in two halves), joint r = {joint.get('outer_radius_m')} m "
        f"(bore {joint.get('inner_radius_m'):.5g} m, {joint.get('length_m')} m at mid-span), "
        f"{unit.get('mass_kg')} kg, E = {unit.get('youngs_modulus_pa'):.3g} Pa, wellbore "
        f"r = {unit.get('wellbore_radius_m')} m; d_min from the joint's radius."
        if unit else "* unit: not recorded.",
        "* validated: the concentric Newtonian unit at these numerics matches the strip integral "
        "of the exact theory (Chen et al. 1976) within 0.7 % in ζ and 0.01 % in f_n at ν = 1e-4 "
        "and 3e-5 m²/s (drillstring/docs/cfd.md, \"The pipe unit\").",
        "",
        "## Files",
        "* `campaign.json`, `runs.csv` (+ `runs.design.json`), `responses.csv` — per run the "
        "unit's ζ (free decay and harmonic), f_n, modal values, the element damper (N·s/m), each "
        "part's added mass, damping, C_m, C_v, and the run's quality state with its reasons.",
        "* `cases/runNNN/unit.json` — the run's spec, every iteration's frequency, amplitude and "
        "measured coefficients, and its result; `cases/runNNN/it<i>-<part>[-x<k>]/` — the "
        "sub-cases of the iterations the readings come from (the one at resonance and its "
        "same-amplitude partner): case.json, status and the last 2.05 periods of the force "
        "history as OpenFOAM wrote them (the analysis fits the last two; the other iterations "
        "steered the search and their coefficients are in unit.json).",
        "",
        "## Regenerate (needs OpenFOAM v1912)",
        "```bash",
        regenerate_command(rec),
        "```",
    ]
    if len(ended) < len(table):
        lines[3:3] = ["", f"PARTIAL: exported before every run ended; the "
                      f"{len(table) - len(ended)} runs not ended were not run to their end "
                      "(they are not failures); `drillrsm cfd run` on the campaign's work "
                      "folder (the full cases, which an export does not keep) resumes it."]
    quality = table[table["state"].isin(("suspect", "failed"))]
    if len(quality):
        lines += ["", "## Suspect and failed runs (left out of the refit by default)", "",
                  "| run | " + " | ".join(f"{c} {units.get(c, '')}".strip() for c in FACTORS)
                  + " | state | reasons |", "|---|---|---|---|---|---|---|---|"]
        for row in quality.itertuples(index=False):
            why = row.reasons if row.state == "suspect" else row.error
            lines.append(f"| {row.run} | {row.dmin:g} | {row.tau:g} | {row.kappa:g} | "
                         f"{row.rho:g} | {row.v:g} | {row.state} | "
                         f"{str(why).replace('|', '/')} |")
        lines += ["", "Gates: " + "; ".join(f"**{k}** — {v}" for k, v in GATES.items()) + "."]
    return "\n".join(lines) + "\n"


#: periods of a unit sub-case's force history an export keeps: the fitted last two and a margin
EXPORT_PERIODS = 2.05


def _export_unit(src: Path, dst: Path, *, dictionaries: bool) -> None:
    """A unit run's export: its unit.json and status, and per sub-case its readings use
    (:func:`_used_cases`) the case.json, status and last periods of the force history; with
    ``dictionaries``, the first such sub-case's dictionaries too."""
    _copy(src / UNIT_FILE, dst / UNIT_FILE)
    _copy(src / KEEP[1], dst / KEEP[1])
    used = _used_cases(src)
    for case in used:
        for rel in KEEP:
            _copy(src / case / rel, dst / case / rel)
        if (src / case / FORCE_FILE).is_file():
            _last_periods(src / case, src / case / FORCE_FILE, dst / case / FORCE_FILE)
    if dictionaries and used:
        for rel in DICTIONARIES:
            _copy(src / used[0] / rel, dst / used[0] / rel, skip=("polyMesh",))


def _used_cases(unit_folder: Path) -> list[str]:
    """Sub-case folders of the iterations a finished unit's readings come from."""
    from drillstring.cfd.resonance import read_unit, used_iterations

    result = read_unit(unit_folder).get("result") or {}
    if result.get("state") != "done":
        return []
    return [part["case"] for it in used_iterations(result["iterations"])
            for part in it["parts"].values()]


def _last_periods(case: Path, history: Path, target: Path) -> None:
    """The force history's header and its rows of the last :data:`EXPORT_PERIODS` periods,
    as OpenFOAM wrote them (the analysis fits the last two periods: the same numbers)."""
    record = case_record(case)
    period = 1.0 / float(record["frequency_hz"])
    end = float(record["end_time_s"])
    keep = []
    for line in history.read_text(encoding="utf-8").splitlines():
        if line.startswith("#") or not line.strip():
            keep.append(line)
            continue
        try:
            t = float(line.split()[0])
        except ValueError:
            continue
        if t >= end - EXPORT_PERIODS * period:
            keep.append(line)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text("\n".join(keep) + "\n", encoding="utf-8")


def _copy(src: Path, dst: Path, skip: tuple[str, ...] = ()) -> None:
    if src.is_dir():
        shutil.copytree(src, dst, ignore=shutil.ignore_patterns(*skip), dirs_exist_ok=True)
    elif src.is_file():
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)
