"""The result of :func:`rsm.optimize`: ranked solutions and what produced them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.optimization.goals import Goal


@dataclass(frozen=True)
class OptimizationResult:
    """Distinct solutions of a desirability optimisation, best first.

    ``solutions`` (indexed 1, 2, ...) has one column per factor (actual units), one per
    response (predicted, back-transformed), ``d_<name>`` per goal and ``desirability`` (D);
    ``coded`` holds the same settings in coded units. ``print()`` shows Design-Expert's
    Constraints and Solutions tables.
    """

    solutions: pd.DataFrame
    goals: list[Goal]
    models: list[ResponseModel]
    factors: tuple[Factor, ...]
    coded: np.ndarray
    region: str | dict
    radius: float | None
    seed: int | None
    starts: int
    low: np.ndarray
    high: np.ndarray
    fixed: dict

    @property
    def best(self) -> pd.Series:
        """The top solution (a row of :attr:`solutions`)."""
        return self.solutions.iloc[0]

    @property
    def desirability(self) -> float:
        """D of the top solution."""
        return float(self.solutions["desirability"].iloc[0])

    def __str__(self) -> str:
        units = {f.name: f.unit for f in self.factors}
        units.update({m.response: m.response_unit for m in self.models})
        lines = ["Constraints"]
        lines += [f"  {g.describe(units.get(g.name, ''))}" for g in self.goals]
        region = self.region if isinstance(self.region, str) else "bounds " + ", ".join(
            f"{k} [{a:g}, {b:g}]" for k, (a, b) in self.region.items())
        if self.radius is not None:
            region += f" (coded radius {self.radius:g})"
        lines += ["", f"Solutions ({len(self.solutions)} distinct; region {region}; "
                      f"{self.starts} local searches from a random screen, seed {self.seed})"]
        shown = [c for c in self.solutions.columns if not c.startswith("d_")]
        header = ["Number"] + [c + (f" [{units[c]}]" if units.get(c) else "")
                               if c != "desirability" else "Desirability" for c in shown]
        rows = [[str(i)] + [f"{v:.4g}" if c != "desirability" else f"{v:.3f}"
                            for c, v in row.items() if c in shown]
                for i, row in self.solutions.iterrows()]
        if rows:
            rows[0].append("Selected")
            header.append("")
        widths = [max(len(r[j]) if j < len(r) else 0 for r in [header, *rows])
                  for j in range(len(header))]
        for r in [header, *rows]:
            lines.append("  " + " ".join(cell.rjust(w) for cell, w in zip(r, widths)).rstrip())
        return "\n".join(lines)
