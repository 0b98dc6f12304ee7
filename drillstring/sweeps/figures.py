"""Sweep figures: small multiples, one figure per group of related metrics.

The simulator reports 50 metrics (bending-moment std and peak-to-peak at 21 joints, four
contact metrics, hook load and WOB mean and std); one plot per metric and parameter made a
100-figure page. :func:`metric_groups` puts metrics that differ only by the joint
(``bending_moment_j{j}_std``) or by the statistic of one signal (``hook_load_mean``,
``hook_load_std``) into one group, and each group is one figure: a panel per metric against
the primary swept parameter (:func:`primary_parameter`), one line per combination of the
other parameters (their median and range above :data:`MAX_LINES` combinations). For an
uncertainty run each panel shows the median over coefficient samples with the central
interval as a band, or, with nothing swept, the histogram with the interval marked.
Figures are bare :class:`matplotlib.figure.Figure` objects (no pyplot).

Examples
--------
>>> groups = metric_groups(["bending_moment_j2_std", "bending_moment_j10_std", "wob_mean",
...                         "wob_std", "amp_m"])
>>> [(g.name, [title for _, title in g.members]) for g in groups]  # doctest: +NORMALIZE_WHITESPACE
[('bending_moment_std', ['j2', 'j10']), ('wob', ['wob_mean [N]', 'wob_std [N]']),
 ('amp_m', ['amp_m'])]
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from drillstring.errors import SimulationError
from drillstring.layout import FLUID_UNITS
from rsm.figure_text import set_title
from rsm.units import pretty

#: Above this many combinations of the other parameters a panel shows their median and range.
MAX_LINES = 8
#: Units of the swept parameters known by their short names (those of ``--grid``).
PARAMETER_UNITS = {"rpm": "rev/min", "t_end": "s",
                   **{name: pretty(unit) for name, unit in FLUID_UNITS.items()}}
#: Units of the contact metrics of :meth:`drillstring.result.SimulationResult.metrics`
#: (the other simulator metrics are named after a signal, see :func:`unit_of`).
CONTACT_UNITS = {"contact_count": "1", "contact_duration": "s", "contact_impulse": "N·s",
                 "contact_peak": "N"}
#: A metric of one joint: ``<signal>_j<joint>_<statistic>``.
JOINT_METRIC = re.compile(r"(?P<signal>.+)_j(?P<joint>\d+)_(?P<stat>[a-z0-9]+)")
#: Panel size (inches) and the most panels side by side (readable at 900 px).
PANEL_IN = (2.4, 1.9)
MAX_COLUMNS = 4


@dataclass(frozen=True)
class MetricGroup:
    """Metrics drawn as one figure: ``members`` are ``(metric, panel title)`` in order."""

    name: str
    title: str
    members: tuple[tuple[str, str], ...]


def parameter_label(name: str) -> str:
    """Axis label of a swept parameter, with its unit when known.

    >>> parameter_label("rpm"), parameter_label("dmin_scale")
    ('rpm [rev/min]', 'dmin_scale')
    """
    unit = PARAMETER_UNITS.get(name)
    return f"{name} [{unit}]" if unit else name


def metric_unit(name: str) -> str | None:
    """The unit of a metric (that of the signal it summarises), None when unknown.

    >>> metric_unit("bending_moment_j11_std"), metric_unit("contact_impulse"), metric_unit("x")
    ('N·m', 'N·s', None)
    """
    from drillstring.result import unit_of

    unit = CONTACT_UNITS.get(name)
    if unit is None:
        try:
            unit = unit_of(name)
        except SimulationError:
            return None
    return unit


def metric_label(name: str) -> str:
    """Axis label of a metric, with its unit when there is one.

    >>> metric_label("bending_moment_j11_std"), metric_label("contact_impulse")
    ('bending_moment_j11_std [N·m]', 'contact_impulse [N·s]')
    >>> metric_label("amplitude_m")  # a custom point function's metric: no unit known
    'amplitude_m'
    """
    unit = metric_unit(name)
    return f"{name} [{unit}]" if unit else name


def metric_groups(metrics: Sequence[str]) -> list[MetricGroup]:
    """Metrics grouped by signal and statistic over joints, or by the signal's statistics.

    Groups keep the order of their first metric; joints are sorted by number.
    """
    joint: dict[str, list[tuple[int, str]]] = {}
    rest: dict[str, list[str]] = {}
    for m in metrics:
        match = JOINT_METRIC.fullmatch(m)
        if match:
            joint.setdefault(f"{match['signal']}_{match['stat']}", []).append(
                (int(match["joint"]), m))
        else:
            rest.setdefault(m.rpartition("_")[0] or m, []).append(m)
    groups: dict[str, MetricGroup] = {}
    for m in metrics:
        match = JOINT_METRIC.fullmatch(m)
        if match:
            key = f"{match['signal']}_{match['stat']}"
            if key not in groups:
                members = sorted(joint[key])
                unit = metric_unit(members[0][1])
                title = (f"{match['signal']}_j*_{match['stat']}" + (f" [{unit}]" if unit else "")
                         + " at each joint j")
                groups[key] = MetricGroup(key, title, tuple((n, f"j{j}") for j, n in members))
            continue
        prefix = m.rpartition("_")[0] or m
        if len(rest[prefix]) == 1:
            groups[m] = MetricGroup(m, metric_label(m), ((m, metric_label(m)),))
        elif prefix not in groups:
            groups[prefix] = MetricGroup(prefix, f"{prefix}_*", tuple(
                (n, metric_label(n)) for n in rest[prefix]))
    return list(groups.values())


def primary_parameter(frame: pd.DataFrame, params: Sequence[str]) -> str | None:
    """The numeric swept parameter with the most distinct values (the first on a tie), the
    x-axis of every panel; None when no numeric parameter varies."""
    numeric = [p for p in params if pd.api.types.is_numeric_dtype(frame[p])
               and not pd.api.types.is_bool_dtype(frame[p]) and frame[p].nunique() > 1]
    return max(numeric, key=lambda p: frame[p].nunique(), default=None)


def _lines(frame: pd.DataFrame, others: list[str]) -> Iterator[tuple[str, pd.DataFrame | None]]:
    if not others:
        yield "", frame
        return
    groups = list(frame.groupby(others, sort=True))
    if len(groups) > MAX_LINES:
        yield f"median over {', '.join(others)}", None
        return
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        yield ", ".join(f"{n} = {v:g}" if isinstance(v, float) else f"{n} = {v}"
                        for n, v in zip(others, key)), group


def _panels(group: MetricGroup, head: str, details: Sequence[str], sharex: bool = True):
    from matplotlib.figure import Figure

    n = len(group.members)
    cols = min(n, MAX_COLUMNS if n > 4 else 2 if n > 1 else 1)
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(max(cols * PANEL_IN[0], 5.0), rows * PANEL_IN[1] + 1.0),
                 layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex=sharex)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    set_title(fig, head, details, fontsize=9)
    return fig, list(axes.flat[:n])


def _finish(fig, axes, group: MetricGroup, xlabel: str | None, ylabel: str | None) -> None:
    for ax, (_, title) in zip(axes, group.members, strict=True):
        ax.set_title(title, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    bottom = {ax.get_subplotspec().colspan.start: ax for ax in axes}  # the lowest per column
    cols = len(bottom)
    for ax in bottom.values() if xlabel else ():
        ax.set_xlabel(xlabel, fontsize=8)
        ax.xaxis.set_tick_params(labelbottom=True)
    if ylabel:
        for ax in axes[::cols]:
            ax.set_ylabel(ylabel, fontsize=8)
    handles, labels = axes[0].get_legend_handles_labels()
    if any(labels):
        fig.legend(handles, labels, loc="outside lower center", fontsize=7,
                   ncols=min(len(labels), 3), frameon=False)


def _common_unit(group: MetricGroup) -> str | None:
    units = {metric_unit(m) for m, _ in group.members}
    unit = units.pop() if len(units) == 1 else None
    return f"[{unit}]" if unit and len(group.members) > 1 else None


def plot_sweep_group(frame: pd.DataFrame, x: str, group: MetricGroup, params: Sequence[str]):
    """The group's metrics against ``x`` over the succeeded points, a panel per metric."""
    ok = frame[frame["status"] == "ok"]
    others = [p for p in params if p != x]
    fig, axes = _panels(group, group.title, [f"one line per {', '.join(others)}"]
                        if others else ())
    for ax, (metric, _) in zip(axes, group.members, strict=True):
        for label, part in _lines(ok, others):
            if part is None:
                stats = ok.groupby(x)[metric].agg(["median", "min", "max"]).sort_index()
                ax.plot(stats.index, stats["median"], "o-", ms=3, label=label)
                ax.fill_between(stats.index, stats["min"], stats["max"], alpha=0.25,
                                label="min–max")
                continue
            part = part.sort_values(x)
            ax.plot(part[x], part[metric], "o-", ms=3, label=label or None)
    _finish(fig, axes, group, parameter_label(x), _common_unit(group))
    return fig


def plot_interval_group(intervals: pd.DataFrame, x: str, group: MetricGroup,
                        params: Sequence[str], level: float):
    """Median and central interval over coefficient samples against ``x``, a panel per metric."""
    others = [p for p in params if p != x]
    fig, axes = _panels(group, group.title, [f"median and {level:.0%} interval over "
                                             "coefficient samples"]
                        + ([f"one line per {', '.join(others)}"] if others else []))
    for ax, (metric, _) in zip(axes, group.members, strict=True):
        rows = intervals[intervals["metric"] == metric]
        for label, part in _lines(rows, others):
            if part is None:
                part = rows.groupby(x)[["median", "lower", "upper"]].median().reset_index()
            part = part.sort_values(x)
            (line,) = ax.plot(part[x], part["median"], "o-", ms=3, label=label or "median")
            ax.fill_between(part[x], part["lower"], part["upper"], color=line.get_color(),
                            alpha=0.25)
    _finish(fig, axes, group, parameter_label(x), _common_unit(group))
    return fig


def plot_distribution_group(frame: pd.DataFrame, intervals: pd.DataFrame, group: MetricGroup,
                            level: float):
    """Histograms over the coefficient samples with the median and central interval."""
    ok = frame[frame["status"] == "ok"]
    fig, axes = _panels(group, group.title, [f"{len(ok)} coefficient samples; median (solid) "
                                             f"and {level:.0%} interval (dashed)"],
                        sharex=False)
    for ax, (metric, _) in zip(axes, group.members, strict=True):
        values = ok[metric].to_numpy(dtype=float)
        ax.hist(values, bins=max(5, int(np.sqrt(values.size))), alpha=0.7)
        row = intervals[intervals["metric"] == metric].iloc[0]
        for edge in (row["lower"], row["upper"]):
            ax.axvline(edge, color="k", linestyle="--", lw=1)
        ax.axvline(row["median"], color="k", lw=1)
    _finish(fig, axes, group, None, "samples")
    for ax, (metric, _) in zip(axes, group.members, strict=True):
        unit = metric_unit(metric)
        ax.set_xlabel(f"[{unit}]" if unit else "value", fontsize=8)
    return fig
