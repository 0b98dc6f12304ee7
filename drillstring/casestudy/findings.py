"""The paper's two qualitative findings, checked on this run's metrics.

Paper §3 (Figs. 19–20) and §5: (1) "models with fixed damping constants
underestimate the bending moment fluctuation at lower speeds"; (2) "at speeds
around 50 rpm, the bond graph model with a fixed damping constant showed
greater well bore interaction than the bond graph model with variable
damping". Each is turned into a comparison of two numbers from metrics.csv and
stated plainly, with the numbers, whichever way it comes out.

Examples
--------
>>> m = pd.DataFrame({"case": ["fixed", "model", "fixed", "model"], "rpm": [30, 30, 50, 50],
...                   "bending_moment_j10_std": [1.0, 2.0, 1.0, 1.0],
...                   "contact_count": [5, 5, 9, 3]})
>>> [f.agrees for f in check_findings(m)]
[True, True]
>>> check_findings(m.assign(contact_count=0))[1].verdict
'not tested'
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

#: metrics.csv columns the findings compare (SimulationResult.metrics): the std of the bending
#: moment at joint 10 (between elements 10 and 11, where the pulse and the unbalance act; the
#: paper's Fig. 19 signal) and the number of wellbore-contact onsets over all end points.
FLUCTUATION = "bending_moment_j10_std"
INTERACTION = "contact_count"
#: "around 50 rpm" (paper §3)
INTERACTION_RPM = 50.0


@dataclass(frozen=True)
class Finding:
    """One of the paper's claims, the numbers that test it here, and the verdict."""

    claim: str
    evidence: str
    agrees: bool | None

    @property
    def verdict(self) -> str:
        if self.agrees is None:
            return "not tested"
        return "agrees with the paper" if self.agrees else "does NOT agree with the paper"


def _pair(metrics: pd.DataFrame, rpm: float, column: str) -> tuple[float, float]:
    rows = metrics[metrics["rpm"] == rpm].set_index("case")[column]
    return float(rows["fixed"]), float(rows["model"])


def check_findings(metrics: pd.DataFrame) -> list[Finding]:
    """Finding 1 at the lowest simulated speed, finding 2 at the speed nearest 50 rpm."""
    speeds = sorted(metrics["rpm"].unique())
    low = speeds[0]
    fixed, model = _pair(metrics, low, FLUCTUATION)
    first = Finding(
        claim="Fixed damping underestimates the bending-moment fluctuation at low speed.",
        evidence=f"at {low:g} rpm the joint-10 bending-moment fluctuation (std) is "
        f"{fixed:.4g} N·m with fixed damping and {model:.4g} N·m with the fitted damping model",
        agrees=fixed < model,
    )
    near = min(speeds, key=lambda r: abs(r - INTERACTION_RPM))
    fixed, model = _pair(metrics, near, INTERACTION)
    if abs(near - INTERACTION_RPM) > 10.0:
        caveat = f" ({near:g} rpm is not near 50 rpm, so this is not a test)"
    elif fixed == model == 0:
        caveat = " (the string never touches the wellbore in either case, so this is not a test)"
    else:
        caveat = ""
    second = Finding(
        claim="Around 50 rpm, fixed damping shows more wellbore interaction than the model.",
        evidence=f"at {near:g} rpm there are {fixed:.0f} wellbore contact events with fixed "
        f"damping and {model:.0f} with the fitted damping model" + caveat,
        agrees=None if caveat else fixed > model,
    )
    return [first, second]
