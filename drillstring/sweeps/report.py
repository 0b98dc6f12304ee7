"""Sweep reports: metric-vs-parameter plots (with intervals for uncertainty runs) and tables.

:func:`write_report` writes one standalone HTML page (built from :mod:`rsm.report`'s
blocks, figures embedded) that opens with a summary, and saves every figure as a
print-resolution PNG in a folder beside it (``<stem>_figures/<metric>_vs_<parameter>.png``):
for a plain sweep, each metric
against each numeric swept parameter, one line per combination of the other
parameters; for an uncertainty run, the median over coefficient samples with
the central interval as a band (or, with no swept parameter, a histogram
with the interval marked). Tables: the points (or the intervals) and the
failed points with their errors. Figures are bare :class:`matplotlib.figure.Figure`
objects (no pyplot, the user's backend untouched). Nothing is written when the
page or any of its PNGs exists, unless ``force``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from drillstring.errors import SimulationError
from drillstring.layout import FLUID_UNITS
from rsm.units import pretty

#: Above this many combinations of the other parameters a plot shows their median.
MAX_LINES = 8
#: Units of the swept parameters known by their short names (those of ``--grid``).
PARAMETER_UNITS = {"rpm": "rev/min", "t_end": "s",
                   **{name: pretty(unit) for name, unit in FLUID_UNITS.items()}}
#: Units of the contact metrics of :meth:`drillstring.result.SimulationResult.metrics`
#: (the other simulator metrics are named after a signal, see :func:`unit_of`).
CONTACT_UNITS = {"contact_count": "1", "contact_duration": "s", "contact_impulse": "N·s",
                 "contact_peak": "N"}


def parameter_label(name: str) -> str:
    """Axis label of a swept parameter, with its unit when known.

    >>> parameter_label("rpm"), parameter_label("dmin_scale")
    ('rpm [rev/min]', 'dmin_scale')
    """
    unit = PARAMETER_UNITS.get(name)
    return f"{name} [{unit}]" if unit else name


def metric_label(name: str) -> str:
    """Axis label of a metric: the unit of the signal it summarises, when there is one.

    >>> metric_label("bending_moment_j11_std"), metric_label("contact_impulse")
    ('bending_moment_j11_std [N·m]', 'contact_impulse [N·s]')
    >>> metric_label("amplitude_m")  # a custom point function's metric: no unit known
    'amplitude_m'
    """
    from drillstring.result import unit_of

    unit = CONTACT_UNITS.get(name)
    if unit is None:
        try:
            unit = unit_of(name)
        except SimulationError:
            return name
    return f"{name} [{unit}]"


def _numeric(frame: pd.DataFrame, columns) -> list[str]:
    return [c for c in columns if pd.api.types.is_numeric_dtype(frame[c])
            and not pd.api.types.is_bool_dtype(frame[c]) and frame[c].nunique() > 1]


def _axes():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.0))
    return fig, fig.add_subplot()


def _lines(frame: pd.DataFrame, x: str, others: list[str]):
    if not others:
        yield "", frame
        return
    groups = list(frame.groupby(others, sort=True))
    if len(groups) > MAX_LINES:
        yield f"median over {', '.join(others)}", None
        return
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        yield ", ".join(f"{n}={v:g}" if isinstance(v, float) else f"{n}={v}"
                        for n, v in zip(others, key)), group


def plot_sweep(frame: pd.DataFrame, x: str, metric: str, params: list[str]):
    """Figure of ``metric`` against ``x`` for succeeded points; one line per other-parameter set."""
    ok = frame[frame["status"] == "ok"]
    others = [p for p in params if p != x]
    fig, ax = _axes()
    for label, group in _lines(ok, x, others):
        if group is None:
            stats = ok.groupby(x)[metric].agg(["median", "min", "max"]).sort_index()
            ax.plot(stats.index, stats["median"], "o-", label=label)
            ax.fill_between(stats.index, stats["min"], stats["max"], alpha=0.25, label="min–max")
            continue
        group = group.sort_values(x)
        ax.plot(group[x], group[metric], "o-", label=label or None)
    ax.set_xlabel(parameter_label(x))
    ax.set_ylabel(metric_label(metric))
    ax.grid(True, alpha=0.3)
    if others:
        ax.legend(fontsize="small")
    return fig


def plot_intervals(intervals: pd.DataFrame, x: str, metric: str, params: list[str], level: float):
    """Median and central interval of ``metric`` over coefficient samples against ``x``."""
    rows = intervals[intervals["metric"] == metric]
    others = [p for p in params if p != x]
    fig, ax = _axes()
    for label, group in _lines(rows, x, others):
        if group is None:
            group = rows.groupby(x)[["median", "lower", "upper"]].median().reset_index()
        group = group.sort_values(x)
        (line,) = ax.plot(group[x], group["median"], "o-", label=label or "median")
        ax.fill_between(group[x], group["lower"], group["upper"], color=line.get_color(),
                        alpha=0.25)
    ax.set_xlabel(parameter_label(x))
    ax.set_ylabel(f"{metric_label(metric)} (median, {level:.0%} interval)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def plot_distribution(frame: pd.DataFrame, metric: str, interval: pd.Series, level: float):
    """Histogram of ``metric`` over the coefficient samples with its central interval."""
    values = frame.loc[frame["status"] == "ok", metric].to_numpy(dtype=float)
    fig, ax = _axes()
    ax.hist(values, bins=max(5, int(np.sqrt(values.size))), alpha=0.7)
    for edge in (interval["lower"], interval["upper"]):
        ax.axvline(edge, color="k", linestyle="--")
    ax.axvline(interval["median"], color="k")
    ax.set_xlabel(metric_label(metric))
    ax.set_ylabel("samples")
    ax.set_title(f"median and {level:.0%} interval over {values.size} samples")
    return fig


def summary_facts(result: Any) -> dict[str, str]:
    """The key figures a sweep report opens with: counts, swept ranges (with units), metrics.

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
    facts = {"Store": str(sweep_result.store.path), "Points": str(sweep_result.summary)}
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
    facts["Metrics"] = str(len(result.metrics))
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


#: Metrics per table of a sweep's points: a page-wide table, never a ten-thousand-pixel one.
METRICS_PER_TABLE = 6
#: Up to this many points, the points table has one column per point (a row per metric).
TRANSPOSE_POINTS = 8


def point_tables(frame: pd.DataFrame, params: list[str]) -> list[str]:
    """The points table as HTML tables that fit a page, labelled with units.

    Few points: one table, a row per metric and a column per point. Many points:
    a row per point, the metrics split over tables of :data:`METRICS_PER_TABLE`.
    """
    from rsm.report import table_html

    metrics = [c for c in frame.columns if c not in ("status", *params)]
    labels = {"status": "Status", **{p: parameter_label(p) for p in params},
              **{m: metric_label(m) for m in metrics}}
    if len(frame) <= TRANSPOSE_POINTS:
        heads = [", ".join(f"{p}={row[p]:g}" if isinstance(row[p], float) else f"{p}={row[p]}"
                           for p in params) or f"point {i + 1}"
                 for i, (_, row) in enumerate(frame.iterrows())]
        wide = frame[["status", *metrics]].rename(columns=labels).T
        wide.columns = heads
        return [table_html(wide.rename_axis("Metric"))]
    chunks = [metrics[i:i + METRICS_PER_TABLE] for i in range(0, len(metrics), METRICS_PER_TABLE)]
    return [table_html(frame[["status", *params, *chunk]].rename(columns=labels), index=False)
            for chunk in chunks or [[]]]


def write_report(result: Any, path: str | os.PathLike, force: bool = False) -> Path:
    """Write the HTML report of a :class:`SweepResult` or :class:`UncertaintyResult` to ``path``.

    A standalone page that opens with a summary (counts, swept ranges, each metric's
    range or widest interval), then the figures (embedded, and each written as a
    print-resolution PNG into ``<stem>_figures/`` beside the page) and the tables.
    Returns the HTML path; refuses to overwrite the page or any of its PNGs unless
    ``force``.
    """
    from drillstring.sweeps.uncertainty import UncertaintyResult
    from rsm.report import (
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
    plots: list[tuple[Any, str, str]] = []  # (figure, title, PNG name)
    if uncertain:
        level = result.level
        intervals = result.intervals()
        xs = _numeric(intervals, params)
        for metric in metrics:
            for x in xs:
                fig = plot_intervals(intervals, x, metric, params, level)
                plots.append((fig, f"{metric} vs {x}", f"{metric}_vs_{x}"))
            if not xs:
                fig = plot_distribution(frame, metric,
                                        intervals[intervals["metric"] == metric].iloc[0], level)
                plots.append((fig, f"{metric} distribution", metric))
        table_title = f"{level:.0%} intervals over coefficient samples"
        shown = {**{p: parameter_label(p) for p in params}, "metric": "Metric",
                 "n": "Samples", "median": "Median", "lower": "Lower", "upper": "Upper",
                 "width": "Width"}
        table = intervals[list(shown)].rename(columns=shown)
    else:
        ok = frame[frame["status"] == "ok"]
        for metric in metrics:
            for x in _numeric(ok, params) if len(ok) else []:
                fig = plot_sweep(frame, x, metric, params)
                plots.append((fig, f"{metric} vs {x}", f"{metric}_vs_{x}"))
        table_title = "Points"
        table = frame[["status", *params, *metrics]]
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
    sections = [section("Summary", facts_html(summary_facts(result))
                        + (table_html(summary, index=False) if len(summary) else ""))]
    if figures:
        sections.append(section("Figures", figures_html(figures)))
    tables = [table_html(table, index=False)] if uncertain else point_tables(table, params)
    sections.append(section(table_title, "".join(tables)))
    if len(failed):
        sections.append(section("Failed points", table_html(
            failed.rename(columns={"error": "Error"}), index=False)))
    title = "Uncertainty report" if uncertain else "Sweep report"
    subtitle = f"Store {sweep_result.store.path}: {sweep_result.summary}."
    return write_page(out, page(title, sections, subtitle=subtitle), force=True)
