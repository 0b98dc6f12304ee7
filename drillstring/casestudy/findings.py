"""The paper's two qualitative findings, checked on this run's metrics.

Paper §3 (Figs. 19–20), §4 and §5: (1) "models with fixed damping constants
underestimate the bending moment fluctuation at lower speeds"; (2) wellbore
interaction, which the paper words two ways, so both readings are judged:

* (2a) §4 Discussion: "at speeds around 50 rpm, the bond graph model with a
  fixed damping constant showed greater well bore interaction than the bond
  graph model with variable damping" — contact counts at the simulated speed
  nearest 50 rpm;
* (2b) §5 Conclusions: "the well bore interaction is exaggerated at higher
  rotational speeds" — contact count and contact impulse at every simulated
  speed above the "around 50 rpm" window (:data:`NEAR_RPM`) where either case
  touches the wellbore.

Each is turned into comparisons of numbers from metrics.csv and stated
plainly, with the numbers, whichever way it comes out:

* the relative difference ``(a − b) / max(|a|, |b|)`` of the two numbers
  decides: above :data:`BAND` the claim agrees, below −:data:`BAND` it does
  not, in between the run is **inconclusive** (the two cases are too close to
  call a direction); when 2b's comparisons (two measures, possibly several
  speeds) do not all come out the same, it is **mixed**;
* a run whose window after the start-up is shorter than
  :data:`MIN_REVOLUTIONS` revolutions of the compared speed is **too short to
  judge** (``--quick``): the numbers are given, the verdict is not;
* a wellbore-interaction reading is **not tested** when neither case touches
  the wellbore at the speeds it concerns; the evidence then gives the largest
  lateral end-point displacement of each case against the radial clearance.

Examples
--------
>>> m = pd.DataFrame({"case": ["fixed", "model"] * 3, "rpm": [30, 30, 50, 50, 120, 120],
...                   "t_end_s": 20.0, "bending_moment_j10_std": [1.0, 2.0, 1.0, 1.0, 1.0, 1.0],
...                   "contact_count": [5, 5, 9, 3, 41, 2],
...                   "contact_impulse": [1.0, 1.0, 2.0, 1.0, 30.0, 1.0]})
>>> [f.outcome for f in check_findings(m)]
['agrees', 'agrees', 'agrees']
>>> check_findings(m.assign(bending_moment_j10_std=[1.0, 1.04, 1.0, 1.0, 1.0, 1.0]))[0].verdict
'inconclusive: the two cases differ by less than 5 %'
>>> [f.outcome for f in check_findings(m.assign(contact_count=0, contact_impulse=0.0))][1:]
['not tested', 'not tested']
>>> check_findings(m.assign(t_end_s=3.0))[0].outcome
'too short'
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from drillstring.casestudy.simulations import TRANSIENT_S

#: metrics.csv columns the findings compare (SimulationResult.metrics): the std of the bending
#: moment at joint 10 (between elements 10 and 11, where the pulse and the unbalance act; the
#: paper's Fig. 19 signal) and the number of wellbore-contact onsets over all end points.
FLUCTUATION = "bending_moment_j10_std"
INTERACTION = "contact_count"
#: "around 50 rpm" (paper §4), within ±NEAR_RPM; 2b's "higher rotational speeds" (paper §5) are
#: the speeds above that window.
INTERACTION_RPM = 50.0
NEAR_RPM = 10.0
#: The measures of wellbore interaction 2b compares (SimulationResult.metrics): contact onsets
#: over all end points and the contact impulse ∫|F| dt summed over them (N·s), with their format.
HIGH_SPEED_MEASURES = {INTERACTION: ("contact events", "{:.0f}"),
                       "contact_impulse": ("contact impulse", "{:.4g} N·s")}
#: Relative differences within ±5 % are inconclusive. At 30 rpm the joint-10 fluctuation of the
#: model case relative to the fixed case is +2.0 % over 3 s, −4.2 % over 10 s, −5.5 % over 20 s,
#: −6.0 % over 40 s and −6.2 % over 60 s (this repository's bundled data, case_config): a
#: difference inside the band can still change sign with the length of the run.
BAND = 0.05
#: The window after the start-up (:data:`~drillstring.casestudy.simulations.TRANSIENT_S`) must
#: span this many revolutions of the compared speed: 10 s at 30 rpm, 6 s at 50 rpm. The
#: unbalance load rotates once per revolution, so a window of one or two revolutions (the 3 s
#: `--quick` run) holds too few cycles for a fluctuation statistic.
MIN_REVOLUTIONS = 5.0

VERDICTS = {
    "agrees": "agrees with the paper",
    "disagrees": "does NOT agree with the paper",
    "inconclusive": f"inconclusive: the two cases differ by less than {100 * BAND:g} %",
    "mixed": "inconclusive: the comparisons do not all point the same way",
    "too short": "not judged: the run is too short to judge",
    "not tested": "not tested",
}


@dataclass(frozen=True)
class Finding:
    """One of the paper's claims, the numbers that test it here, and the outcome.

    ``outcome`` is one of the keys of :data:`VERDICTS`; ``rpm`` the simulated speeds its
    numbers come from (the report puts those runs' simulation warnings beside it).
    """

    claim: str
    evidence: str
    outcome: str
    rpm: tuple[float, ...] = ()

    @property
    def verdict(self) -> str:
        return VERDICTS[self.outcome]


def relative_difference(a: float, b: float) -> float:
    """``(a − b) / max(|a|, |b|)``, 0 when both are 0.

    >>> relative_difference(105.0, 100.0)
    0.047619047619047616
    """
    scale = max(abs(a), abs(b))
    return 0.0 if scale == 0 else (a - b) / scale


def _outcome(difference: float, window_s: float, rpm: float) -> str:
    """The outcome of a claim "a exceeds b" with ``difference`` = relative_difference(a, b)."""
    if window_s * rpm / 60.0 < MIN_REVOLUTIONS:
        return "too short"
    if abs(difference) <= BAND:
        return "inconclusive"
    return "agrees" if difference > 0 else "disagrees"


@dataclass(frozen=True)
class _Comparison:
    fixed: float
    model: float
    difference: float
    outcome: str
    span: str


def _compare(metrics: pd.DataFrame, rpm: float, column: str, larger: str) -> _Comparison:
    """Fixed vs model ``column`` at ``rpm``, judged for the claim that case ``larger`` exceeds."""
    rows = metrics[metrics["rpm"] == rpm].set_index("case")
    fixed, model = float(rows.loc["fixed", column]), float(rows.loc["model", column])
    diff = relative_difference(fixed, model) if larger == "fixed" else relative_difference(
        model, fixed)
    window = float(rows["t_end_s"].min()) - TRANSIENT_S
    span = (f"; the {window:g} s analysed after the start-up span {window * rpm / 60.0:.2g} "
            f"revolutions (at least {MIN_REVOLUTIONS:g} needed)")
    return _Comparison(fixed, model, diff, _outcome(diff, window, rpm), span)


def _fluctuation(metrics: pd.DataFrame, low: float) -> Finding:
    c = _compare(metrics, low, FLUCTUATION, larger="model")
    return Finding(
        claim="(1) Fixed damping underestimates the bending-moment fluctuation at low speed.",
        evidence=f"at {low:g} rpm the joint-10 bending-moment fluctuation (std) is "
        f"{c.fixed:.4g} N·m with fixed damping and {c.model:.4g} N·m with the fitted damping "
        f"model (model {100 * c.difference:+.1f} % relative to the larger){c.span}",
        outcome=c.outcome, rpm=(float(low),),
    )


def _clearance_note(metrics: pd.DataFrame, rpm: float) -> str:
    if "end_displacement_max_mm" not in metrics.columns:
        return ""
    rows = metrics[metrics["rpm"] == rpm].set_index("case")
    reach = rows["end_displacement_max_mm"]
    return (f": the largest lateral end-point displacement is {reach['fixed']:.4g} mm with fixed "
            f"damping and {reach['model']:.4g} mm with the model, against a radial clearance of "
            f"{rows['clearance_mm'].iloc[0]:.4g} mm")


def _interaction(metrics: pd.DataFrame, near: float) -> Finding:
    c = _compare(metrics, near, INTERACTION, larger="fixed")
    outcome, caveat = c.outcome, c.span
    if abs(near - INTERACTION_RPM) > NEAR_RPM:
        caveat, outcome = f" ({near:g} rpm is not near 50 rpm, so this is not a test)", "not tested"
    elif c.fixed == c.model == 0:
        caveat = (" (the string never touches the wellbore in either case, so this is not a "
                  f"test{_clearance_note(metrics, near)})")
        outcome = "not tested"
    return Finding(
        claim="(2a, as the paper's §4 Discussion words it) Around 50 rpm, fixed damping shows "
        "more wellbore interaction than the model.",
        evidence=f"at {near:g} rpm there are {c.fixed:.0f} wellbore contact events with fixed "
        f"damping and {c.model:.0f} with the fitted damping model" + caveat,
        outcome=outcome, rpm=(float(near),),
    )


def _combined(outcomes: list[str]) -> str:
    """One outcome for several comparisons: theirs if they all agree, else ``mixed``."""
    return outcomes[0] if len(set(outcomes)) == 1 else "mixed"


def _interaction_high(metrics: pd.DataFrame) -> Finding:
    claim = ("(2b, as the paper's §5 Conclusions words it) Fixed damping exaggerates the "
             "wellbore interaction at higher rotational speeds.")
    higher = [r for r in sorted(metrics["rpm"].unique()) if r > INTERACTION_RPM + NEAR_RPM]
    if not higher:
        return Finding(claim, f"no speed above {INTERACTION_RPM + NEAR_RPM:g} rpm was "
                       "simulated, so this is not a test", "not tested")
    speeds = tuple(float(r) for r in higher)
    touching = [r for r in higher if metrics.loc[metrics["rpm"] == r, INTERACTION].max() > 0]
    if not touching:
        return Finding(claim, f"at {', '.join(f'{r:g}' for r in higher)} rpm the string never "
                       "touches the wellbore in either case, so this is not a test"
                       f"{_clearance_note(metrics, higher[-1])} at {higher[-1]:g} rpm",
                       "not tested", speeds)
    parts, outcomes = [], []
    for r in reversed(touching):
        numbers = []
        for column, (name, fmt) in HIGH_SPEED_MEASURES.items():
            c = _compare(metrics, r, column, larger="fixed")
            outcomes.append(c.outcome)
            numbers.append(f"{name} {fmt.format(c.fixed)} with fixed damping and "
                           f"{fmt.format(c.model)} with the model (fixed "
                           f"{100 * c.difference:+.1f} % relative to the larger)")
        parts.append(f"at {r:g} rpm: " + ", ".join(numbers) + c.span)
    quiet = [r for r in higher if r not in touching]
    if quiet:
        parts.append(f"no contact in either case at {', '.join(f'{r:g}' for r in quiet)} rpm")
    return Finding(claim, "; ".join(parts), _combined(outcomes), speeds)


#: How the verdicts are reached, for the report.
RULE = ("Each claim compares numbers of this run: a relative difference within "
        f"±{100 * BAND:g} % of the larger is inconclusive; a run whose window after the "
        f"start-up spans fewer than {MIN_REVOLUTIONS:g} revolutions of the compared speed is "
        "too short to judge; with no wellbore contact in either case a wellbore-interaction "
        "claim is not tested. The paper words finding 2 two ways: its §4 Discussion says "
        "\"at speeds around 50 rpm\" (2a, judged at the simulated speed nearest 50 rpm, "
        f"within ±{NEAR_RPM:g} rpm), its §5 Conclusions says \"exaggerated at higher rotational "
        "speeds\" (2b, judged on contact count and contact impulse at every simulated speed "
        f"above {INTERACTION_RPM + NEAR_RPM:g} rpm where either case touches; all of these "
        "comparisons must point the same way). The fixed-damping case has no fluid inputs (no "
        "fluid damping model, drag or buoyancy), so no choice of fluid setting can make it "
        "touch the wellbore at a speed where it does not.")


def simulation_notes(metrics: pd.DataFrame, finding: Finding) -> list[str]:
    """The simulator's warnings and the model's data-range excursions of the runs a finding's
    numbers come from (metrics.csv ``warnings`` and ``outside_data``), one sentence each."""
    rows = metrics[metrics["rpm"].isin(finding.rpm)]
    notes = []
    for row in rows.sort_values(["rpm", "case"]).itertuples(index=False):
        where = f"{row.case} case at {row.rpm:g} rpm"
        if str(getattr(row, "outside_data", "") or "") not in ("", "nan"):
            notes.append(f"Outside the data ({where}): {row.outside_data}.")
        for text in str(getattr(row, "warnings", "") or "").split(" | "):
            if text and text != "nan":
                notes.append(f"Simulation warning ({where}): {text}")
    return notes


def check_findings(metrics: pd.DataFrame) -> list[Finding]:
    """Finding 1 at the lowest simulated speed, 2a at the speed nearest 50 rpm, 2b above it."""
    speeds = sorted(metrics["rpm"].unique())
    near = min(speeds, key=lambda r: abs(r - INTERACTION_RPM))
    return [_fluctuation(metrics, speeds[0]), _interaction(metrics, near),
            _interaction_high(metrics)]
