"""Half-normal and Pareto plots of two-level factorial effects, with Lenth's margins.

Both take the :class:`rsm.fit.effects.Effects` of :func:`rsm.effects`.

- :func:`half_normal`: |effect| against half-normal probability (Daniel 1959);
  inactive effects fall on the line through the origin with slope PSE, active
  ones lie to the right of it and beyond the ME / SME lines.
- :func:`pareto`: |t| = |effect| / PSE as bars, largest first, with the t limit
  (ME / PSE) and the Bonferroni limit (SME / PSE), as Design-Expert draws it.

Examples
--------
>>> import rsm
>>> f = [rsm.Factor(n, -1, 1) for n in "ABC"]
>>> runs = rsm.factorial(f, randomize=False).to_frame()
>>> runs["y"] = [10.0, 30.0, 11.0, 29.0, 12.0, 33.0, 10.5, 31.5]
>>> fig = half_normal(rsm.effects(runs, "y", f, response_unit="%"))
>>> fig.axes[0].get_xlabel()
'|Effect| on y [%]'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.special
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from rsm.fit.effects import Effects

#: How many of the largest effects get their term written beside them.
LABELLED = 6


def _unit(eff: Effects) -> str:
    return f" [{eff.response_unit}]" if eff.response_unit else ""


def half_normal(eff: Effects) -> Figure:
    """|effect| vs half-normal probability, PSE line, ME and SME marked (see the module doc)."""
    table = eff.table.iloc[::-1]  # smallest first
    a = table["effect"].abs().to_numpy()
    m = a.size
    prob = 0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m  # Daniel's plotting positions
    z = scipy.special.ndtri(prob)
    fig = Figure(figsize=(5.5, 4.2), layout="constrained")
    ax = fig.add_subplot()
    colors = np.where(table["effect"].to_numpy() >= 0, "C3", "C0")
    ax.scatter(a, z, s=20, c=colors, zorder=3)
    zs = np.array([0.0, z[-1] * 1.05])
    ax.plot(zs * eff.pse, zs, color="0.4", lw=1, label=f"PSE = {eff.pse:.4g} (Lenth)")
    ax.axvline(eff.me, color="C1", lw=1, ls="--", label=f"ME = {eff.me:.4g}")
    ax.axvline(eff.sme, color="C3", lw=1, ls=":", label=f"SME = {eff.sme:.4g}")
    for term, x, y in list(zip(table.index, a, z, strict=True))[-LABELLED:]:
        ax.annotate(term, (x, y), xytext=(4, -3), textcoords="offset points", fontsize=7)
    ticks = np.array([0, 20, 50, 70, 80, 90, 95, 99])
    ticks = ticks[(ticks / 100 <= prob[-1] + 1e-9) | (ticks == 0)]
    ax.set_yticks(scipy.special.ndtri(0.5 + 0.5 * ticks / 100), [str(t) for t in ticks])
    ax.set_xlim(0, max(a.max(), eff.sme) * 1.12)
    ax.set_xlabel(f"|Effect| on {eff.response}{_unit(eff)}")
    ax.set_ylabel("Half-Normal Probability [%]")
    ax.set_title("Half-Normal Plot (red: positive, blue: negative effect)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    return fig


def pareto(eff: Effects) -> Figure:
    """|t| of every effect as bars, largest first, with the t and Bonferroni limits."""
    table = eff.table
    t = (table["effect"].abs() / eff.pse).to_numpy()
    m = t.size
    fig = Figure(figsize=(max(5.0, 0.32 * m + 1.5), 4.0), layout="constrained")
    ax = fig.add_subplot()
    colors = np.where(table["effect"].to_numpy() >= 0, "C3", "C0")
    ax.bar(np.arange(m), t, color=colors)
    ax.axhline(eff.me / eff.pse, color="C1", lw=1, ls="--",
               label=f"t-value limit {eff.me / eff.pse:.3g}")
    ax.axhline(eff.sme / eff.pse, color="C3", lw=1, ls=":",
               label=f"Bonferroni limit {eff.sme / eff.pse:.3g}")
    ax.set_xticks(np.arange(m), list(table.index), rotation=60, ha="right", fontsize=7)
    ax.set_xlabel("Term (red: positive, blue: negative effect)")
    ax.set_ylabel("t-value of |Effect| [1]")
    ax.set_title(f"Pareto Chart of effects on {eff.response} (PSE {eff.pse:.4g}"
                 f"{_unit(eff)})", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3, axis="y")
    return fig
