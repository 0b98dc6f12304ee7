"""Damping estimators. Each takes a free-decay window ``(t, x)`` and returns an :class:`Estimate`.

* :mod:`.logdec` — the paper's Eq. 1–2 on (refined) peaks;
* :mod:`.regression` — ln(peak amplitude) against peak time;
* :mod:`.nls` — least-squares damped sinusoid(s) with offset and drift;
* :mod:`.pencil` — matrix-pencil poles with model-order selection;
* :mod:`.hilbert` — band-passed Hilbert envelope and ζ(A).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rsm.decay.modal import Mode


@dataclass
class Estimate:
    """What an estimator found in one window.

    ``modes`` sorted by amplitude (largest first); ``baseline`` is the offset
    and drift that were removed, as ``(c0, c1)`` with ``x ≈ c0 + c1 (t - t[0])``;
    ``fitted`` is the model evaluated on the window (or None); ``peaks`` the
    (time, amplitude) pairs used, if any.
    """

    method: str
    modes: list[Mode]
    baseline: tuple[float, float] = (0.0, 0.0)
    baseline_stderr: tuple[float, float] = (math.nan, math.nan)
    fitted: np.ndarray | None = None
    peaks: tuple[np.ndarray, np.ndarray] | None = None
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def primary(self) -> Mode:
        """The first (dominant) mode."""
        return self.modes[0]
