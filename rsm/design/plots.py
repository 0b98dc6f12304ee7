"""Design evaluation plots: Design-Expert's fraction-of-design-space (FDS) graph.

Examples
--------
>>> import rsm
>>> fs = [rsm.Factor(n, -1, 1) for n in "AB"]
>>> ev = rsm.evaluate(rsm.central_composite(fs, seed=0), "quadratic", points=2000)
>>> fds_plot(ev).axes[0].get_xlabel()
'fraction of design space (dimensionless, 0–1)'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rsm.design.evaluate import DesignEvaluation


def fds_plot(evaluation: DesignEvaluation, target: float | None = None) -> Figure:
    """The FDS curve: standard error of the predicted mean (σ units) against the fraction of
    the design space at or below it; ``target`` draws a reference line (e.g. a required
    precision d/σ)."""
    from matplotlib.figure import Figure

    curve = evaluation.fds_curve
    fig = Figure(figsize=(6.0, 4.2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(curve["fraction"], curve["std_error"], color="tab:blue", linewidth=2)
    mean_se = float(curve["std_error"].mean())
    ax.axhline(mean_se, color="0.5", linestyle=":", linewidth=1,
               label=f"mean std error {mean_se:.3g} σ")
    if target is not None:
        ax.axhline(target, color="tab:red", linestyle="--", label=f"target {target:g} σ")
    ax.set_xlim(0, 1)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("fraction of design space (dimensionless, 0–1)")
    ax.set_ylabel("std error of predicted mean (σ units)")
    ax.set_title(f"FDS graph: {evaluation.n_runs} runs, {len(evaluation.estimable)} "
                 "estimable columns", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return fig
