"""The :class:`DecayResult` of :func:`rsm.decay.analyze`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rsm.decay.flags import FLAGS
from rsm.decay.modal import Mode
from rsm.decay.trace import Trace

#: columns of :meth:`DecayResult.to_dict`, in order
COLUMNS = (
    "zeta", "zeta_percent", "zeta_stderr", "f_n", "f_d", "omega_n", "delta", "zeta_logdec",
    "method",
    "n_cycles", "samples_per_cycle", "snr_db", "amplitude", "offset", "drift", "start", "end",
    "n_modes", "coulomb_decrement", "unit", "flags",
)


@dataclass
class DecayResult:
    """Damping ratio and natural frequency of one free decay.

    Units: ``zeta`` is a **fraction** (0.02 means 2 % of critical), never
    percent; ``f_n``/``f_d`` in Hz, ``omega_n`` in rad/s; ``delta`` is the
    logarithmic decrement per period (dimensionless); ``amplitude``, ``offset``
    in the trace's SI ``unit``, ``drift`` in unit/s; ``start``/``end`` in s.
    ``zeta`` is NaN when the viscous ratio is not meaningful (``linear-decay``).
    ``flags`` name warnings (see :data:`rsm.decay.flags.FLAGS`); ``notes``
    explain them in words. ``zeta_logdec`` is the paper's Eq. 1–2 on refined
    peaks of the offset/drift-free main mode, reported beside the primary
    estimate. ``modes`` lists every mode found (largest first; ``zeta``/``f_n``
    are the first one's); ``trace`` is the analysed window, ``fitted`` the model
    on it, ``peaks`` the (time, amplitude) pairs used; ``extras`` holds
    method-specific output, e.g. ``"zeta_of_amplitude"``, ``"zeta0"`` and
    ``"zeta_per_amplitude"`` (ζ = ζ0 + ζ1·A) for ``method="hilbert"``.

    Examples
    --------
    >>> from rsm.decay import analyze, synthetic
    >>> res = analyze(synthetic(zeta=0.02, f_n=5.0))
    >>> row = res.to_dict()
    >>> round(row["zeta"], 6), round(row["f_n"], 6), row["flags"], len(row) == len(COLUMNS)
    (0.02, 5.0, '', True)
    """

    zeta: float
    zeta_stderr: float
    delta: float
    f_d: float
    f_n: float
    omega_n: float
    n_cycles: float
    samples_per_cycle: float
    snr_db: float
    method: str
    flags: list[str]
    notes: list[str]
    zeta_logdec: float = math.nan
    amplitude: float = math.nan
    offset: float = 0.0
    drift: float = 0.0
    start: float = math.nan
    end: float = math.nan
    modes: list[Mode] = field(default_factory=list)
    coulomb_decrement: float = math.nan
    unit: str = ""
    trace: Trace | None = field(default=None, repr=False)
    fitted: np.ndarray | None = field(default=None, repr=False)
    peaks: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)
    extras: dict[str, Any] = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Flat row for a table; ``flags`` joined with ``";"``."""
        row = {k: getattr(self, k) for k in COLUMNS
               if k not in ("zeta_percent", "n_modes", "flags")}
        # Published damping models (the paper's Eq. 6) are in percent of critical;
        # both columns travel so a fit can use either without a unit slip.
        row["zeta_percent"] = 100.0 * self.zeta
        row["n_modes"] = len(self.modes)
        row["flags"] = ";".join(self.flags)
        return {k: row[k] for k in COLUMNS}

    def __str__(self) -> str:
        src = f" of {self.trace.path}" if self.trace is not None and self.trace.path else ""
        lines = [
            f"Decay analysis{src} (method: {self.method})",
            f"  damping ratio   zeta = {self.zeta:.5g} ± {self.zeta_stderr:.2g}  "
            f"(fraction; {100 * self.zeta:.3g} % of critical)",
            f"  log decrement  delta = {self.delta:.5g}   logdec zeta = {self.zeta_logdec:.5g}",
            f"  natural freq.    f_n = {self.f_n:.5g} Hz  (omega_n = {self.omega_n:.5g} rad/s, "
            f"f_d = {self.f_d:.5g} Hz)",
            f"  window {self.start:.4g}–{self.end:.4g} s, {self.n_cycles:.1f} cycles, "
            f"{self.samples_per_cycle:.1f} samples/cycle, SNR {self.snr_db:.1f} dB",
        ]
        if len(self.modes) > 1:
            lines.append("  modes: " + ", ".join(
                f"{m.f_n:.4g} Hz ζ={m.zeta:.4g} A={m.amplitude:.3g}" for m in self.modes))
        if not math.isnan(self.coulomb_decrement):
            lines.append(f"  linear amplitude loss {self.coulomb_decrement:.4g} {self.unit} "
                         "per cycle")
        for name in self.flags:
            lines.append(f"  [{name}] {FLAGS[name]}")
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)
