"""Diagnostic figure of a :class:`DecayResult`: trace, peaks, fitted model, residual.

:func:`plot` draws one result. :class:`DecayFigure` keeps the figure, its axes and its line
artists and redraws them for each result. ``drillrsm decay --plots`` writes one PNG per
trace with :meth:`DecayFigure.png`: the axes are set to round limits (the outer ticks of the
data range, a 1-2-5 bound for the residual), the frame, ticks, labels and legend of each set
of limits are drawn once and kept as a background, and each trace only draws its lines and
title onto it (matplotlib's blitting) — a tenth of building a figure per trace, which made
``--plots`` ten times slower than the analysis.
"""

from __future__ import annotations

import math
import os
import re
from typing import TYPE_CHECKING

import numpy as np

from rsm.decay.result import DecayResult
from rsm.errors import RsmError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: Size of the diagnostic figure, inches.
SIZE = (8.0, 5.0)
#: Resolution of the per-trace PNGs of ``drillrsm decay --plots`` (800 x 500 px, a screen's
#: worth; report figures are written at :data:`rsm.fileio.PRINT_DPI`).
BATCH_DPI = 100


class DecayFigure:
    """The two panels of the diagnostic plot, redrawn for each :class:`DecayResult`.

    ``ax`` is a pair of Axes to draw into (default: a new bare
    :class:`~matplotlib.figure.Figure`, no pyplot).

    Examples
    --------
    >>> from rsm.decay import analyze, synthetic
    >>> fig = DecayFigure()
    >>> fig.draw(analyze(synthetic(noise=0.02, seed=0))).axes[0].get_title()[:10]
    'ζ = 0.0199'
    """

    def __init__(self, ax: tuple[Axes, Axes] | None = None):
        if ax is None:
            from matplotlib.figure import Figure

            fig = Figure(figsize=SIZE, layout="constrained")
            ax = tuple(fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]}))
        self.top, self.bottom = ax
        self.figure = self.top.figure
        top = self.top
        self.trace = top.plot([], [], lw=0.8, color="0.3", label="trace")[0]
        self.fitted = top.plot([], [], lw=1.0, color="C0", label="fitted model")[0]
        self.peaks = top.plot([], [], "o", ms=3, color="C1", label="peaks")[0]
        self.upper = top.plot([], [], "--", lw=0.8, color="C2", label="envelope")[0]
        self.lower = top.plot([], [], "--", lw=0.8, color="C2")[0]
        self.residual = self.bottom.plot([], [], lw=0.6, color="C3")[0]
        top.legend(fontsize=7, loc="upper right")
        for ax in (top, self.bottom):  # short tick labels (×10^k beside the axis)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        self.bottom.set_xlabel("t [s]")
        self.title = top.set_title("", fontsize=9)
        self._backgrounds: dict = {}
        self._palette = None  # PIL palette image of the first PNG

    def draw(self, result: DecayResult) -> Figure:
        """The figure showing ``result`` (its trace, fit, peaks, envelope and residual)."""
        tr = result.trace
        if tr is None:
            raise RsmError("plot: this result carries no trace")
        empty = np.empty(0)
        unit = f" [{tr.unit}]" if tr.unit else ""  # none: the title says so
        # the file's channel name without the unit it may carry (the trace is in SI)
        name = re.sub(r"\s*[\[(][^\[(]*[\])]\s*$", "", str(tr.meta.get("channel") or "")) or "x"
        self.trace.set_data(tr.t, tr.x)
        fitted = result.fitted is not None
        self.fitted.set_data((tr.t, result.fitted) if fitted else (empty, empty))
        self.residual.set_data((tr.t, tr.x - result.fitted) if fitted else (empty, empty))
        base = result.offset + result.drift * (tr.t - tr.t[0])
        if result.peaks is not None and len(result.peaks[0]):
            tp, ap = result.peaks
            self.peaks.set_data(tp, ap + np.interp(tp, tr.t, base))
        else:
            self.peaks.set_data(empty, empty)
        if math.isfinite(result.zeta) and result.modes:
            env = result.amplitude * np.exp(-result.modes[0].sigma * (tr.t - tr.t[0]))
            self.upper.set_data(tr.t, base + env)
            self.lower.set_data(tr.t, base - env)
        else:
            self.upper.set_data(empty, empty)
            self.lower.set_data(empty, empty)
        self.title.set_text(_title(result))
        self.top.set_ylabel(name + unit)
        self.bottom.set_ylabel("residual" + unit)
        for ax in (self.top, self.bottom):
            ax.relim()
            ax.autoscale_view()
        return self.figure

    @property
    def _lines(self) -> tuple:
        return (self.trace, self.fitted, self.peaks, self.upper, self.lower, self.residual)

    def png(self, result: DecayResult, dpi: int) -> bytes:
        """The PNG of ``result`` at ``dpi``, drawn onto the cached background of its limits."""
        import io

        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from PIL import Image

        self.draw(result)
        tr = result.trace
        residual = self.residual.get_ydata()
        text = self.title.get_text()
        limits = (*_round_limits(float(tr.t[0]), float(tr.t[-1])),
                  *_round_limits(*self.top.dataLim.intervaly),
                  _bound((float(np.min(residual)), float(np.max(residual))) if len(residual)
                         else (1.0, 1.0)),
                  self.top.get_ylabel(), dpi)
        canvas = self.figure.canvas
        if not isinstance(canvas, FigureCanvasAgg):
            canvas = FigureCanvasAgg(self.figure)
        self._apply(limits)
        background = self._backgrounds.get(limits)
        if background is None:
            # frame, ticks, labels and legend; the title's two lines as blanks so the first
            # layout leaves room for them, and that layout is kept for the later ones
            for line in self._lines:
                line.set_visible(False)
            self.title.set_text(" \n ")
            self.figure.set_dpi(dpi)
            canvas.draw()
            self.figure.set_layout_engine("none")
            background = self._backgrounds[limits] = canvas.copy_from_bbox(self.figure.bbox)
            self.title.set_text(text)
            for line in self._lines:
                line.set_visible(True)
        canvas.restore_region(background)
        for artist in (*self._lines, self.title):
            artist.axes.draw_artist(artist)
        # a palette PNG: the plot has a few colours and their anti-aliased blends, which 256
        # colours keep; the first plot's palette serves the later ones (the same colours), so
        # mapping onto it and encoding take a fifth of the time of an RGBA PNG, for a third of
        # the bytes
        image = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(),
                                 "raw", "RGBA", 0, 1).convert("RGB")
        if self._palette is None:
            self._palette = image.quantize(256, method=Image.Quantize.FASTOCTREE)
        buf = io.BytesIO()
        image.quantize(palette=self._palette, dither=Image.Dither.NONE).save(
            buf, format="png", compress_level=1)
        return buf.getvalue()

    def _apply(self, limits: tuple) -> None:
        t0, t1, lo, hi, r, *_ = limits
        self.top.set_xlim(t0, t1)
        self.top.set_ylim(lo, hi)
        self.bottom.set_ylim(-r, r)


def _title(result: DecayResult) -> str:
    title = f"ζ = {result.zeta:.4g}, f_n = {result.f_n:.4g} Hz ({result.method})"
    notes = list(result.flags)
    if result.trace is not None and not result.trace.unit:
        notes.append("the file gives no unit for the signal (--unit sets it)")
    return title + ("\n" + ", ".join(notes) if notes else "")


def _round_limits(lo: float, hi: float) -> tuple[float, float]:
    """The outer ticks around ``lo … hi`` (round numbers, so traces share backgrounds).

    >>> _round_limits(0.03, 2.98)
    (0.0, 3.0)
    """
    from matplotlib.ticker import MaxNLocator

    ticks = MaxNLocator(6).tick_values(lo, hi)
    return float(ticks[0]), float(ticks[-1])


def _bound(limits: tuple[float, float]) -> float:
    """The 1-2-5 number at or above the largest |limit| (the residual panel's ±bound).

    >>> float(f"{_bound((-3.1e-6, 2e-6)):.3g}")
    5e-06
    """
    top = max(abs(limits[0]), abs(limits[1])) or 1.0
    scale = 10.0 ** math.floor(math.log10(top))
    return next(m * scale for m in (1.0, 2.0, 5.0, 10.0) if m * scale >= top * (1 - 1e-12))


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
    if result.trace is None:
        raise RsmError("plot: this result carries no trace")
    if ax is None and save is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=SIZE, layout="constrained")
        ax = tuple(fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]}))
    fig = DecayFigure(ax).draw(result)
    if save is not None:
        from rsm.fileio import write_figure

        write_figure(fig, save, force=force)
    return fig
