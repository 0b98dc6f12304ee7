"""The case study end to end: design → traces → ζ → refit → code → simulations → report.

Every stage reads the previous stage's files in the output folder and writes
its own, so a run can be resumed or redone from any stage:

============  ==========================================  ===========================
stage         reads                                       writes
============  ==========================================  ===========================
design        —                                           design.csv, design.design.json
traces        design.csv (or the user's runs + traces,    traces/ (runs.csv, *.out, …;
              or the shipped OpenFOAM campaign)           a CFD campaign folder)
responses     traces/runs.csv + trace files               responses.csv
fit           responses.csv                               zeta_model.json, anova.csv,
                                                          refit_vs_published.csv, fit.json
codegen       zeta_model.json                             zeta_model.py/.h/.mo/.txt/.tex
simulate      zeta_model.json                             simulations/*.parquet, metrics.csv
report        everything above                            report.md, report.html, figures/
============  ==========================================  ===========================

Examples
--------
>>> STAGES[0], STAGES[-1]
('design', 'report')
"""

from __future__ import annotations

import json
import math
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from drillstring.casestudy import STAGES
from drillstring.casestudy.design import CASE_FACTORS, DEFAULT_SEED, case_units
from rsm.design.runsheet import RunSheet
from rsm.errors import RsmError
from rsm.fileio import write_text_atomic

#: Paper §3 / Fig. 19–20 compare speeds; 95.5 rpm is the reference model's 10 rad/s set-point;
#: 120 rpm is the lowest tried speed at which the fixed-damping string touches the wellbore
#: (it first touches between 110 and 120 rpm), so the paper's Conclusion reading of finding 2
#: ("exaggerated at higher rotational speeds") can be tested.
DEFAULT_RPM = (30.0, 50.0, 70.0, 95.5, 120.0)
QUICK_RPM = (30.0, 50.0)
DEFAULT_T_END = 20.0
QUICK_T_END = 3.0
FACTOR_NAMES = tuple(f.name for f in CASE_FACTORS)


@dataclass(frozen=True)
class Settings:
    """What a case-study run does (the CLI's options)."""

    out: Path
    rpm: tuple[float, ...] = DEFAULT_RPM
    t_end: float = DEFAULT_T_END
    seed: int = DEFAULT_SEED
    traces: Path | None = None
    runs: Path | None = None
    units: tuple[tuple[str, str], ...] = ()
    force: bool = False
    progress: bool = False
    source: str = "virtual"
    keep_suspect: bool = False

    def __post_init__(self) -> None:
        # Every option is checked here, before the first stage writes anything.
        from drillstring.casestudy.simulations import TRANSIENT_S

        if not (math.isfinite(self.t_end) and self.t_end > TRANSIENT_S):
            raise RsmError(f"--t-end {self.t_end:g}: the simulated time per run must be a "
                           f"number of seconds above the {TRANSIENT_S:g} s start-up transient "
                           "that the metrics leave out (e.g. 20)")
        bad = [r for r in self.rpm if not (math.isfinite(r) and r > 0)]
        if bad or not self.rpm:
            raise RsmError(f"--rpm {bad or 'empty'}: give positive finite speeds in rev/min")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise RsmError(f"--seed {self.seed!r}: give a whole number >= 0")

    @classmethod
    def make(cls, out, quick: bool = False, rpm: Sequence[float] | None = None,
             t_end: float | None = None, **kw) -> Settings:
        """Settings with the default or ``quick`` speeds and simulated time filled in."""
        return cls(out=Path(out), rpm=tuple(rpm or (QUICK_RPM if quick else DEFAULT_RPM)),
                   t_end=float((QUICK_T_END if quick else DEFAULT_T_END) if t_end is None
                               else t_end), **kw)


#: The CFD unit campaign's damper model (ln of the element damper, N·s/m), written by the fit
#: stage when the responses carry it and used by the simulate stage instead of the ζ model.
DAMPER_MODEL = "damper_model.json"

#: The file each stage reads from an earlier stage (path in the output folder, that stage).
INPUTS = {
    "traces": ("design.csv", "design"),
    "responses": ("traces/runs.csv", "traces"),
    "fit": ("responses.csv", "responses"),
    "codegen": ("zeta_model.json", "fit"),
    "simulate": ("zeta_model.json", "fit"),
    "report": ("responses.csv", "responses"),
}


def _need(s: Settings, stage: str) -> Path:
    """The input file of ``stage`` in the output folder; RsmError naming it if it is missing."""
    name, producer = INPUTS[stage]
    path = s.out / name
    if not path.is_file():
        raise RsmError(f"{path} is missing: the {stage!r} stage reads it; run the {producer!r} "
                       f"stage first (--stages {producer},{stage}) or choose the -o folder that "
                       "holds it")
    return path


def _check_user_traces(s: Settings) -> None:
    """``--traces DIR`` must be a folder and ``--runs CSV`` a file."""
    if not Path(s.traces).is_dir():
        raise RsmError(f"--traces {s.traces}: no such folder; give the folder that holds the "
                       "trace files named in --runs")
    if not Path(s.runs).is_file():
        raise RsmError(f"--runs {s.runs}: no such file; give the run table CSV (columns run, "
                       f"trace, {', '.join(FACTOR_NAMES)}), e.g. {Path(s.traces) / 'runs.csv'}")


def check_inputs(s: Settings, stages: Sequence[str]) -> None:
    """Before anything is written: every input the ``stages`` do not make themselves exists.

    >>> check_inputs(Settings(out=Path("/nonexistent")), ["design", "traces"])
    >>> try:
    ...     check_inputs(Settings(out=Path("/nonexistent")), ["fit"])
    ... except RsmError as exc:
    ...     print(str(exc).split(":")[0])
    /nonexistent/responses.csv is missing
    """
    made: set[str] = set()
    for stage in stages:
        if stage == "traces" and s.traces is not None:
            _check_user_traces(s)
        elif stage in INPUTS and INPUTS[stage][1] not in made:
            _need(s, stage)
        made.add(stage)


def stage_design(s: Settings) -> Path:
    """Face-centred CCD + D-optimal augmentation → design.csv (+ design.design.json)."""
    from drillstring.casestudy.design import case_study_design

    design = case_study_design(s.seed)
    return design.save(s.out / "design.csv", force=s.force)[0]


def stage_traces(s: Settings) -> Path:
    """The shipped OpenFOAM campaign (``source="cfd"``), virtual FSI lab traces for
    design.csv, or the user's own (``--traces`` + ``--runs``)."""
    from drillstring.casestudy import virtual_lab

    folder = s.out / "traces"
    if s.traces is None and s.source == "cfd":
        from drillstring.casestudy.cfd_source import copy_campaign

        return copy_campaign(folder, force=s.force)
    if s.traces is None:
        sheet = RunSheet.read(_need(s, "traces"))
        virtual_lab.write_trace_set(sheet, folder, seed=s.seed, force=s.force,
                                    progress=s.progress)
        return folder / "runs.csv"
    _check_user_traces(s)
    sheet = RunSheet.read(s.runs, units=dict(s.units))
    if "trace" not in sheet.frame.columns:
        raise RsmError(f"{s.runs}: no column 'trace'; the run table needs a run id, trace "
                       f"(file name inside {s.traces}) and {list(FACTOR_NAMES)}")
    runs = case_units(sheet)
    for name in runs.frame["trace"]:
        src = Path(s.traces) / name
        if not src.is_file():
            raise RsmError(f"{s.runs}: trace {name!r} not found in {s.traces}")
        target = folder / name
        if target.exists() and not s.force:
            raise RsmError(f"{target} exists; pass --force to overwrite it")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, target)
    runs.write(folder / "runs.csv", force=s.force)
    return folder / "runs.csv"



def stage_responses(s: Settings) -> Path:
    """Decay analysis of every trace → responses.csv (ζ as a fraction and in percent, f_n);
    for a CFD campaign the forced-run (or free-decay) analysis of its histories."""
    from drillstring.casestudy import cfd_source
    from drillstring.casestudy.responses import responses_table

    runs_csv = _need(s, "responses")
    if cfd_source.is_campaign(runs_csv.parent):
        table = cfd_source.responses_table(runs_csv.parent, progress=s.progress)
    else:
        table = responses_table(runs_csv, progress=s.progress)
    return write_text_atomic(s.out / "responses.csv", table.to_csv(index=False), force=s.force)


def stage_fit(s: Settings) -> Path:
    """Reduced-cubic backward-elimination refit → zeta_model.json, ANOVA, comparison tables."""
    from drillstring.casestudy import refit
    from drillstring.casestudy.cfd_source import is_campaign, transform_for

    responses = pd.read_csv(_need(s, "fit"))
    transform = transform_for(responses) if is_campaign(s.out / "traces") else None
    result = refit.fit_zeta(responses, transform=transform, keep_suspect=s.keep_suspect)
    published_fit = refit.fit_published_terms(responses, transform=transform,
                                              keep_suspect=s.keep_suspect)
    comparison = refit.compare_with_published(result, published_fit)
    path = result.save(s.out / "zeta_model.json", force=s.force)
    write_text_atomic(s.out / "anova.csv", result.anova.to_csv(index_label="source"),
                      force=s.force)
    write_text_atomic(s.out / "refit_vs_published.csv", comparison.to_csv(index=False),
                      force=s.force)
    summary = {
        "fit_statistics": dict(result.stats),
        "n_runs_used": int(result.model.provenance.get("n_runs", len(responses))),
        "n_runs_total": len(responses),
        "terms": result.terms,
        "max_prediction_gap_pp": refit.prediction_gap(result),
        "prediction_tolerance_pp": refit.PREDICTION_TOLERANCE_PP,
        "coefficient_tolerance": refit.COEFFICIENT_TOLERANCE,
        "large_t": refit.LARGE_T,
        "transform": "none" if transform is None else transform.kind,
        "keep_suspect": s.keep_suspect,
        "states": ({k: int(v) for k, v in responses["state"].value_counts().items()}
                   if "state" in responses else {}),
    }
    if refit.DAMPER in responses:   # a unit campaign: the damper the CFD measured, as a model
        damper = refit.fit_damper(responses, keep_suspect=s.keep_suspect)
        damper.save(s.out / DAMPER_MODEL, force=s.force)
        summary["damper_model"] = {"file": DAMPER_MODEL, "terms": damper.terms,
                                   "fit_statistics": dict(damper.stats),
                                   "n_runs_used": int(damper.model.provenance.get("n_runs", 0))}
    write_text_atomic(s.out / "fit.json", json.dumps(summary, indent=2, default=float) + "\n",
                      force=s.force)
    return path


def stage_codegen(s: Settings) -> list[Path]:
    """Generated code for the refitted model: Python/numba, C header, Modelica, 20-sim, LaTeX."""
    from rsm import codegen
    from rsm.targets import SUFFIX

    model_path = _need(s, "codegen")
    written = [codegen.write_module(model_path, s.out / "zeta_model.py", force=s.force)]
    for target, suffix in SUFFIX.items():
        if target == "python":
            continue
        text = codegen.TARGETS[target](model_path)
        written.append(write_text_atomic(s.out / f"zeta_model{suffix}", text, force=s.force))
    return written


def stage_simulate(s: Settings) -> Path:
    """Reference string with fixed damping vs the refitted model at each speed → metrics.csv."""
    from drillstring.casestudy.simulations import run_simulations

    model_path = _need(s, "simulate")
    if (s.out / DAMPER_MODEL).is_file():   # the CFD's measured damper, not a ζ through a rule
        model_path = s.out / DAMPER_MODEL
    metrics = run_simulations(model_path, s.out / "simulations", rpm=s.rpm, t_end=s.t_end,
                              force=s.force, progress=s.progress)
    return write_text_atomic(s.out / "metrics.csv", metrics.to_csv(index=False), force=s.force)


def stage_report(s: Settings) -> Path:
    """report.md, report.html and figures/*.png from the files of the other stages."""
    from drillstring.casestudy.report import write_report

    _need(s, "report")
    return write_report(s.out, force=s.force)


RUNNERS = {
    "design": stage_design, "traces": stage_traces, "responses": stage_responses,
    "fit": stage_fit, "codegen": stage_codegen, "simulate": stage_simulate,
    "report": stage_report,
}


def run_casestudy(settings: Settings, stages: Sequence[str] = STAGES) -> Path:
    """Run ``stages`` in order (default: all) into ``settings.out``; returns report.html's path.

    With user traces (``settings.traces``) the design stage is skipped: the
    run table already says where each run sits in the box.
    """
    from drillstring.casestudy.cfd_source import SOURCES

    if settings.source not in SOURCES:
        raise RsmError(f"case-study source {settings.source!r}: choose one of {SOURCES}")
    unknown = [st for st in stages if st not in RUNNERS]
    if unknown:
        raise RsmError(f"unknown case-study stage(s) {unknown}; choose from {list(STAGES)}")
    if settings.traces is not None and settings.runs is None:
        raise RsmError("--traces needs --runs (a CSV with run, trace and the five factors)")
    stages = [st for st in stages if not (st == "design" and settings.traces is not None)]
    check_inputs(settings, stages)
    settings.out.mkdir(parents=True, exist_ok=True)
    for stage in stages:
        RUNNERS[stage](settings)
    return settings.out / "report.html"
