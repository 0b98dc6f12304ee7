"""The case study's CFD source: the shipped OpenFOAM campaign instead of the virtual lab.

``datasets/openfoam_campaign`` is an exported campaign folder
(:mod:`drillstring.cfd.folder`: run sheet of the case-study design with its units,
per-case records, statuses and force/motion histories). The traces stage copies it into
``<out>/traces``; the responses stage analyses the histories there with
:func:`drillstring.cfd.collect.collect` (forced runs: added mass and damping → ζ, f_n;
free decays: :mod:`rsm.decay`) and takes the factors in the case study's units from the
campaign's run sheet. Nothing here runs OpenFOAM.

The default source is ``cfd`` only when the shipped campaign is complete:
every case was run to its end — done, or failed with its reason recorded (a
formulation that diverges there is a result about that part of the box, which
the report states); otherwise ``virtual`` (:func:`default_source`).

Examples
--------
>>> default_source() in SOURCES
True
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd

from drillstring.casestudy.design import CASE_FACTORS
from rsm.errors import RsmError

SOURCES = ("cfd", "virtual")
DATASET = "openfoam_campaign"


def shipped_campaign() -> Path | None:
    """Folder of the shipped campaign, or None when this installation has none."""
    from rsm.datasets import data_dir

    folder = data_dir() / DATASET
    return folder if (folder / "campaign.json").is_file() else None


def completion(folder: str | Path) -> tuple[int, int, int]:
    """(done cases, failed cases, all cases) of a campaign folder."""
    from drillstring.cfd.folder import status_table

    state = status_table(folder)["state"]
    return int((state == "done").sum()), int((state == "failed").sum()), len(state)


def default_source() -> str:
    """``"cfd"`` when every case of the shipped campaign was run (done or failed), else
    ``"virtual"``."""
    folder = shipped_campaign()
    if folder is None:
        return "virtual"
    done, failed, total = completion(folder)
    return "cfd" if total and done and done + failed == total else "virtual"


def copy_campaign(target: Path, force: bool = False, source: Path | None = None) -> Path:
    """Copy the shipped (or ``source``) campaign into ``target``; returns its runs.csv."""
    source = source or shipped_campaign()
    if source is None:
        raise RsmError(f"no OpenFOAM campaign is shipped with this installation (datasets/"
                       f"{DATASET}); use --source virtual, or regenerate it with "
                       "`drillrsm cfd campaign` (needs OpenFOAM)")
    if target.exists() and any(target.iterdir()):
        if not force:
            raise RsmError(f"{target} exists; pass --force to overwrite it")
        shutil.rmtree(target)
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("README.md"))
    return target / "runs.csv"


def is_campaign(folder: Path) -> bool:
    """Whether ``folder`` (the case study's traces folder) holds a CFD campaign."""
    return (folder / "campaign.json").is_file()


def responses_table(folder: Path, progress: bool = False) -> pd.DataFrame:
    """The campaign's responses with the case study's columns first (ζ in percent), the
    factors in the case study's units (:data:`~drillstring.casestudy.design.CASE_FACTORS`)."""
    from drillstring.cfd.collect import collect
    from drillstring.cfd.folder import Campaign

    sheet = Campaign.open(folder).sheet
    table = collect(folder, write=False, progress=progress)
    for factor in CASE_FACTORS:
        try:
            table[factor.name] = sheet.values(factor.name, factor.unit)
        except RsmError as exc:
            raise RsmError(f"{folder}: {exc}") from None
    table["run"] = pd.to_numeric(table["run"])
    names = [f.name for f in CASE_FACTORS]
    lead = ["run", *names, "zeta", "zeta_percent", "f_n"]
    return table[lead + [c for c in table.columns if c not in lead]]


#: ζ_max/ζ_min of the responses above which the CFD refit models ln ζ (Box–Cox λ = 0)
LOG_RATIO = 10.0


def transform_for(responses: pd.DataFrame):
    """``Transform("ln")`` when the CFD ζ span more than :data:`LOG_RATIO` (the usual Box–Cox
    advice, and it keeps the refitted ζ positive), else None (ζ modelled as is, like Eq. 6).

    >>> transform_for(pd.DataFrame({"zeta_percent": [0.5, 2.0, 300.0]})).kind
    'ln'
    >>> transform_for(pd.DataFrame({"zeta_percent": [3.0, 26.0]})) is None
    True
    """
    import numpy as np

    from rsm.transform import Transform

    z = responses["zeta_percent"].to_numpy(dtype=float)
    z = z[np.isfinite(z)]
    if z.size and z.min() > 0 and z.max() / z.min() > LOG_RATIO:
        return Transform("ln")
    return None


def describe(folder: Path) -> str:
    """One sentence: what the campaign is (method, runs done, OpenFOAM version, cost)."""
    import json

    from drillstring.cfd.folder import read_status, status_table

    record = json.loads((folder / "campaign.json").read_text(encoding="utf-8"))
    status = status_table(folder)
    done = status[status["state"] == "done"]
    num = record.get("numerics", {})
    if record.get("method") == "unit":
        from drillstring.cfd.collect import collect
        from drillstring.cfd.quality import counts

        table = collect(folder, write=False)
        subs = [read_status(p) for p in folder.glob("cases/*/it*-*")]
        versions = sorted({str(s.get("openfoam_version", "?")) for s in subs if s})
        n = counts(table["state"])
        return (f"OpenFOAM {', '.join(versions) or '?'} campaign of the pipe unit (two 2-D "
                f"sections per iteration forced at the unit's wet frequency; mesh level "
                f"{num.get('mesh_level')}, {num.get('cells_around') or 'level'} cells around, "
                f"{num.get('steps_per_period')} steps per period): {len(table)} runs, "
                f"{n['done']} done, {n['suspect']} suspect, {n['failed']} failed; "
                f"{len(subs)} sub-cases, solver wall time "
                f"{sum(float(s.get('wall_time_s') or 0) for s in subs) / 3600:.2f} h in all")
    versions = sorted({str(read_status(folder / "cases" / c).get("openfoam_version", "?"))
                       for c in done["case"]})
    return (f"OpenFOAM {', '.join(versions) or '?'} campaign ({record.get('method')} method, "
            f"mesh level {num.get('mesh_level')}, {num.get('steps_per_period')} steps per period, "
            f"{num.get('periods')} periods, amplitude {num.get('amplitude_m')} m): "
            f"{len(done)} of {len(status)} cases done, "
            f"{int((status['state'] == 'failed').sum())} failed; solver wall time per case "
            f"{done['wall_s'].median():.0f} s median ({done['wall_s'].sum() / 3600:.2f} h in all)"
            if len(done) else f"{len(status)} cases, none done")


def _forced_histories(folder: Path, row) -> list[tuple[str, Path]]:
    """(label, case folder) of the forced histories behind a run: the case itself, or for a
    unit run the body and joint sub-cases of its resonance iteration."""
    import json

    if not str(row.trace).endswith("unit.json"):
        return [("section", folder / "cases" / row.case)]
    record = json.loads((folder / row.trace).read_text("utf-8"))
    iterations = [it for it in record["result"]["iterations"] if not it.get("slope")]
    last = iterations[-1]
    return [(part, folder / "cases" / row.case / last["parts"][part]["case"])
            for part in ("joint", "body")]


def example_fits_figure(folder: Path, responses: pd.DataFrame, path: Path):
    """Force per length of the runs with the lowest, median and highest ζ, with the fitted
    first harmonic over the analysis window (forced runs; for a unit run its joint and body
    sections at the unit's resonance)."""
    import numpy as np

    from drillstring.casestudy.figures import _subplots, save_png
    from drillstring.cfd.case import FORCE_FILE, read_record
    from drillstring.cfd.forced import analyze_forced_case
    from drillstring.cfd.section import Section
    from rsm.decay import read

    good = responses[np.isfinite(responses["zeta_percent"])].sort_values("zeta_percent")
    picks = good.iloc[[0, len(good) // 2, len(good) - 1]].drop_duplicates("run")
    panels = [(row, label, case) for row in picks.itertuples(index=False)
              for label, case in _forced_histories(folder, row)]
    fig, axes = _subplots(len(panels), 1, figsize=(8, 2.2 * len(panels)), squeeze=False)
    for ax, (row, label, case) in zip(axes[:, 0], panels, strict=True):
        rec = read_record(case)
        section = Section(**rec["section"])
        trace = read(case / FORCE_FILE, format="openfoam", signal="total_x")
        res = analyze_forced_case(case, transient_periods=rec["numerics"]["periods"] - 2.0)
        w = 2 * np.pi * res.frequency
        ax.plot(trace.t, trace.x / section.depth_m, color="0.3", lw=1, label="OpenFOAM")
        tw = trace.t[trace.t >= res.start]
        fit = res.extras["force_sin"] * np.sin(w * tw) + res.extras["force_cos"] * np.cos(w * tw)
        ax.plot(tw, fit, "--", color="tab:red", lw=1.2, label="first harmonic (fit window)")
        ax.set_ylabel("force [N/m]")
        ax.set_title(f"run {row.run} ({label}, gap {rec['d_min_simulated_mm']:.3g} mm, "
                     f"{res.frequency:.4g} Hz, A {1e3 * res.amplitude:.2g} mm): d_min "
                     f"{row.dmin:g} mm, τ {row.tau:g} Pa, κ {row.kappa:g} Pa·sⁿ, ρ {row.rho:g} "
                     f"kg/m³, v {row.v:g} m/s → unit ζ = {row.zeta_percent:.3g} %", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)
