"""Diagnostic figure of a :class:`DecayResult`: trace, peaks, fitted model, residual."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np

from rsm.decay.result import DecayResult
from rsm.errors import RsmError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def plot(
    result: DecayResult, save: str | os.PathLike | None = None,
    ax: tuple[Axes, Axes] | None = None, force: bool = False,
) -> Figure:
    """Two panels: the trace with the fitted model, peaks and envelope; the residual.

    Returns the matplotlib Figure; with ``save`` it is also written as PNG
    (an existing file only with ``force``). ``ax``: a pair of Axes to draw into.
    Without ``ax`` and ``save`` the figure comes from pyplot (shown by the user's
    backend); with ``save`` it is a bare :class:`matplotlib.figure.Figure`, so
    saving never touches pyplot or the backend.

    Examples
    --------
    >>> from rsm.decay import analyze, synthetic
    >>> fig = plot(analyze(synthetic(noise=0.02, seed=0)))
    >>> len(fig.axes)
    2
    """
    tr = result.trace
    if tr is None:
        raise RsmError("plot: this result carries no trace")
    if ax is None:
        if save is None:
            import matplotlib.pyplot as plt

            fig = plt.figure(figsize=(8, 5))
        else:
            from matplotlib.figure import Figure

            fig = Figure(figsize=(8, 5))
        top, bottom = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    else:
        top, bottom = ax
        fig = top.figure
    unit = f" [{tr.unit}]" if tr.unit else ""
    top.plot(tr.t, tr.x, lw=0.8, color="0.3", label="trace")
    if result.fitted is not None:
        top.plot(tr.t, result.fitted, lw=1.0, color="C0", label="fitted model")
        bottom.plot(tr.t, tr.x - result.fitted, lw=0.6, color="C3")
    bottom.set_ylabel("residual" + unit)
    base = result.offset + result.drift * (tr.t - tr.t[0])
    if result.peaks is not None and len(result.peaks[0]):
        tp, ap = result.peaks
        top.plot(tp, ap + np.interp(tp, tr.t, base), "o", ms=3, color="C1", label="peaks")
    if math.isfinite(result.zeta) and result.modes:
        env = result.amplitude * np.exp(-result.modes[0].sigma * (tr.t - tr.t[0]))
        top.plot(tr.t, base + env, "--", lw=0.8, color="C2", label="envelope")
        top.plot(tr.t, base - env, "--", lw=0.8, color="C2")
    title = f"ζ = {result.zeta:.4g}, f_n = {result.f_n:.4g} Hz ({result.method})"
    if result.flags:
        title += "\n" + ", ".join(result.flags)
    top.set_title(title, fontsize=9)
    top.set_ylabel("x" + unit)
    bottom.set_xlabel("t [s]")
    top.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    if save is not None:
        from rsm.fileio import write_figure

        write_figure(fig, save, force=force)
    return fig
