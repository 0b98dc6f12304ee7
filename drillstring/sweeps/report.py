"""Sweep reports: what was run, small-multiple figures per metric group, and tables.

:func:`write_report` writes one standalone HTML page (built from :mod:`rsm.report_blocks`,
figures embedded) that opens with what was run (preset, damping, drag, fluid, the simulated
time and the metrics window: :func:`run_facts`) and a summary, then one figure per group of
related metrics (:mod:`drillstring.sweeps.figures`: a panel per metric against the primary
swept parameter; for an uncertainty run the median with the central interval as a band, or a
histogram with nothing swept), and saves every figure as a print-resolution PNG in a folder
beside it (``<stem>_figures/<group>_vs_<parameter>.png``). Tables: the points (or the
intervals), laid out to fit a page, and the failed points with their errors. Nothing is
written when the page or any of its PNGs exists, unless ``force``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from drillstring.errors import SimulationError
from drillstring.layout import FLUID_UNITS
from drillstring.sweeps.figures import (
    metric_groups,
    metric_label,
    parameter_label,
    plot_distribution_group,
    plot_interval_group,
    plot_sweep_group,
    primary_parameter,
)
from rsm.units import pretty


def summary_facts(result: Any) -> dict[str, str]:
    """The key figures of the summary: counts, swept ranges (with units), metrics.

    >>> from types import SimpleNamespace
    >>> frame = pd.DataFrame({"status": ["ok", "ok", "failed"], "rpm": [30.0, 60.0, 90.0],
    ...                       "amplitude_m": [1.0, 2.0, None]})
    >>> res = SimpleNamespace(frame=frame, parameters=("rpm",), metrics=["amplitude_m"],
    ...                       summary="3 points", store=SimpleNamespace(path="s"))
    >>> summary_facts(res)["rpm [rev/min]"]
    '30 to 90 (3 values)'
    """
    from drillstring.sweeps.uncertainty import SAMPLE, UncertaintyResult

    uncertain = isinstance(result, UncertaintyResult)
    sweep_result = result.sweep if uncertain else result
    frame = sweep_result.frame
    facts = {"Points": str(sweep_result.summary)}
    for name in result.parameters:
        values = frame[name].dropna().unique()
        if pd.api.types.is_numeric_dtype(frame[name]) and len(values) > 1:
            facts[parameter_label(name)] = (f"{np.min(values):g} to {np.max(values):g} "
                                            f"({len(values)} values)")
        else:
            facts[parameter_label(name)] = ", ".join(str(v) for v in values[:6])
    if uncertain:
        samples = frame[SAMPLE].nunique() if SAMPLE in frame else 0
        facts["Coefficient samples"] = f"{samples} per point"
        facts["Interval"] = f"central {result.level:.0%}"
    groups = metric_groups(result.metrics)
    facts["Metrics"] = f"{len(result.metrics)} in {len(groups)} group(s)"
    facts["Store"] = f"{sweep_result.store.path}/"
    return facts


#: The published models a configuration names by key (``damping_model="eq6"``).
PUBLISHED = {"eq6": "published Eq. 6 (ζ, reduced cubic)",
             "eq7": "published Eq. 7 (F_a, inverse square root)"}


def _model_name(model: Any) -> str:
    if isinstance(model, str) and model in PUBLISHED:
        return PUBLISHED[model]
    if isinstance(model, str | os.PathLike):
        return f"model file {model}"
    response = getattr(getattr(model, "model", model), "response", None)
    return f"fitted model of {response}" if response else type(model).__name__


def run_facts(config: Any, preset: str | None = None, parameters: Sequence[str] = (),
              point: Any = None) -> dict[str, str]:
    """What a simulator sweep ran, in words: preset, damping, drag, buoyancy, fluid (the swept
    inputs named as such), simulated time and the metrics window of ``point`` (default: the
    sweeps' default point).

    >>> from drillstring import presets
    >>> facts = run_facts(presets.corrected(fluid="constant"), "corrected", ["rpm", "rho"])
    >>> facts["Fluid"]
    'constant: tau 5 Pa, kappa 1 Pa·s^n, v 0.75 m/s; rho swept'
    >>> facts["Metrics window"]
    't ≥ 0.5 s (the start-up left out) of 100 s'
    >>> run_facts(presets.reference_2022(), "reference-2022", ["rpm", "rho"])["Fluid"]
    'constant: tau 5 Pa, kappa 1 Pa·s^n, v 0.75 m/s; rho swept'
    >>> run_facts(presets.reference_2022(), "reference-2022", ["rpm"])["Fluid"][:52]
    "noise inputs over time (the reference's, amplitudes "
    """
    from drillstring.sweeps.points import default_point, metrics_window

    swept = set(parameters)
    m = config.models
    facts = {"Preset": preset} if preset else {}
    if "damping" in swept:
        facts["Damping"] = "swept"
    elif m.damping == "fixed":
        facts["Damping"] = f"fixed R = {m.damping_value:g} N·s/m"
    elif m.damping == "zeta":
        facts["Damping"] = f"fixed ζ = {m.damping_value:g} % of critical"
    else:
        facts["Damping"] = _model_name(m.damping_model)
    facts["Drag"] = "none" if m.drag_model is None else _model_name(m.drag_model)
    facts["Buoyancy"] = "on" if m.buoyancy else "off"
    f = config.fluid
    # sweeping a fluid input makes the fluid constant at the other inputs' values
    # (drillstring.config.apply_overrides), whatever the preset's fluid is
    if f.kind == "constant" or swept & set(FLUID_UNITS):
        fixed = [f"{name} {getattr(f, name):g} {pretty(unit)}"
                 for name, unit in FLUID_UNITS.items() if name not in swept]
        facts["Fluid"] = "constant: " + ", ".join(fixed) + (
            "; " + ", ".join(n for n in FLUID_UNITS if n in swept) + " swept"
            if swept & set(FLUID_UNITS) else "")
    elif f.kind == "noise":
        facts["Fluid"] = "noise inputs over time (the reference's, amplitudes " + ", ".join(
            f"{name} {a:g} {pretty(unit)}" for (name, unit), a in
            zip(FLUID_UNITS.items(), f.amplitudes, strict=True)) + ")"
    else:
        facts["Fluid"] = f"{f.kind} inputs over time"
    t_end = "swept" if "t_end" in swept else f"{config.t_end:g} s"
    facts["Simulated time"] = t_end
    window = metrics_window(default_point() if point is None else point)
    if window:
        facts["Metrics window"] = window + ("" if "t_end" in swept else f" of {t_end}")
    return facts


def metric_summary(result: Any) -> pd.DataFrame:
    """One row per metric: its range over the succeeded points (with its unit), or for an
    uncertainty run the medians' range and the widest interval."""
    from drillstring.sweeps.uncertainty import UncertaintyResult

    rows = []
    if isinstance(result, UncertaintyResult):
        intervals = result.intervals()
        for metric in result.metrics:
            part = intervals[intervals["metric"] == metric]
            if part.empty:
                continue
            widest = part.loc[part["width"].idxmax()]
            where = ", ".join(f"{p} = {widest[p]:g}" for p in result.parameters)
            rows.append({"Metric": metric_label(metric), "Lowest median": part["median"].min(),
                         "Highest median": part["median"].max(),
                         f"Widest {result.level:.0%} interval": widest["width"],
                         "at": where or "(one point)"})
        return pd.DataFrame(rows)
    ok = result.frame[result.frame["status"] == "ok"]
    for metric in result.metrics:
        x = pd.to_numeric(ok[metric], errors="coerce").dropna()
        if len(x):
            rows.append({"Metric": metric_label(metric), "Minimum": x.min(), "Median": x.median(),
                         "Maximum": x.max()})
    return pd.DataFrame(rows)


#: Up to this many points, the points table has one column per point (a row per metric);
#: the point's parameters head the columns, one header row per parameter.
TRANSPOSE_POINTS = 8
#: More points: a table per metric group with at most this many metrics (short names).
METRICS_PER_TABLE = 7


def point_tables(frame: pd.DataFrame, params: list[str], metrics: Sequence[str]) -> list[str]:
    """The points table as HTML tables that fit a page (900 px), labelled with units.

    Few points: one table, a row per metric and a column per point, headed by the values of
    the swept parameters. Many points: a row per point, one table per metric group (split
    every :data:`METRICS_PER_TABLE` metrics), the group's members by their short names.
    """
    from rsm.report_blocks import esc, table_html

    if len(frame) <= TRANSPOSE_POINTS:
        wide = frame[["status", *metrics]].rename(
            columns={"status": "Status", **{m: metric_label(m) for m in metrics}}).T
        if params:
            wide.columns = pd.MultiIndex.from_frame(
                frame[params].map(lambda v: f"{v:g}" if isinstance(v, float) else str(v))
                .rename(columns=parameter_label))
        else:
            wide.columns = [f"point {i + 1}" for i in range(len(frame))]
        return [table_html(wide.rename_axis("Metric"))]
    labels = {"status": "Status", **{p: parameter_label(p) for p in params}}
    out = []
    for group in metric_groups(metrics):
        members = list(group.members)
        for i in range(0, len(members), METRICS_PER_TABLE):
            chunk = members[i:i + METRICS_PER_TABLE]
            shown = frame[["status", *params, *(m for m, _ in chunk)]].rename(
                columns={**labels, **dict(chunk)})
            out.append(f"<h3>{esc(group.title)}</h3>" + table_html(shown, index=False))
    return out


def _figures(result: Any, uncertain: bool) -> list[tuple[Any, str, str]]:
    """(figure, caption, PNG name) per metric group."""
    frame = (result.sweep if uncertain else result).frame
    params = list(result.parameters)
    out = []
    if uncertain:
        intervals = result.intervals()
        x = primary_parameter(intervals, params)
        for group in metric_groups(result.metrics):
            if x is None:
                fig = plot_distribution_group(frame, intervals, group, result.level)
                out.append((fig, f"{group.title}: distribution", group.name))
            else:
                fig = plot_interval_group(intervals, x, group, params, result.level)
                out.append((fig, f"{group.title} vs {x}", f"{group.name}_vs_{x}"))
        return out
    ok = frame[frame["status"] == "ok"]
    x = primary_parameter(ok, params) if len(ok) else None
    for group in metric_groups(result.metrics) if x is not None else []:
        out.append((plot_sweep_group(frame, x, group, params), f"{group.title} vs {x}",
                    f"{group.name}_vs_{x}"))
    return out


def write_report(result: Any, path: str | os.PathLike, force: bool = False,
                 about: Mapping[str, str] | None = None) -> Path:
    """Write the HTML report of a :class:`SweepResult` or :class:`UncertaintyResult` to ``path``.

    A standalone page that opens with what was run (``about``, e.g. :func:`run_facts` of
    the sweep's configuration; the CLI passes it) and a summary (counts, swept ranges, each
    metric's range or widest interval), then one figure per metric group (embedded, and each
    written as a print-resolution PNG into ``<stem>_figures/`` beside the page) and the
    tables. Returns the HTML path; refuses to overwrite the page or any of its PNGs unless
    ``force``.
    """
    from drillstring.sweeps.uncertainty import UncertaintyResult
    from rsm.report_blocks import (
        FigureWriter,
        facts_html,
        figures_folder,
        figures_html,
        page,
        section,
        table_html,
        write_page,
    )

    out = Path(path)
    if out.exists() and not force:
        raise SimulationError(f"{out} exists; pass force=True (CLI: --force) to overwrite it")
    uncertain = isinstance(result, UncertaintyResult)
    sweep_result = result.sweep if uncertain else result
    frame = sweep_result.frame
    params = list(result.parameters)
    metrics = sweep_result.metrics
    plots = _figures(result, uncertain)
    folder = figures_folder(out)
    existing = [f"{folder.name}/{name}.png" for _, _, name in plots
                if (folder / f"{name}.png").exists()]
    if existing and not force:
        raise SimulationError(f"{out.parent}: figures {existing} exist; pass force=True "
                              "(CLI: --force) to overwrite them or choose another report path")
    writer = FigureWriter(folder, force=True)  # checked just above
    figures = [writer.html(fig, title, name) for fig, title, name in plots]
    failed = frame.loc[frame["status"] == "failed", [*params, "error"]]
    summary = metric_summary(result)
    sections = []
    if about:
        sections.append(section("What was run", facts_html(dict(about))))
    sections.append(section("Summary", facts_html(summary_facts(result))
                            + (table_html(summary, index=False) if len(summary) else "")))
    if figures:
        sections.append(section("Figures", figures_html(figures)))
    if uncertain:
        level = result.level
        shown = {**{p: parameter_label(p) for p in params}, "metric": "Metric",
                 "n": "Samples", "median": "Median", "lower": "Lower", "upper": "Upper",
                 "width": "Width"}
        intervals = result.intervals()
        intervals["metric"] = intervals["metric"].map(metric_label)
        sections.append(section(f"{level:.0%} intervals over coefficient samples", table_html(
            intervals[list(shown)].rename(columns=shown), index=False)))
    else:
        sections.append(section("Points", "".join(point_tables(frame, params, metrics))))
    if len(failed):
        sections.append(section("Failed points", table_html(
            failed.rename(columns={"error": "Error"}), index=False)))
    title = "Uncertainty report" if uncertain else "Sweep report"
    subtitle = f"Results from the sweep store {sweep_result.store.path}/: {sweep_result.summary}."
    return write_page(out, page(title, sections, subtitle=subtitle), force=True)
