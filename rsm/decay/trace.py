"""The :class:`Trace`: one decay signal in SI units with where it came from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rsm.errors import RsmError


@dataclass(frozen=True)
class Trace:
    """A time history ``x(t)`` in SI units.

    Attributes
    ----------
    t : seconds, strictly increasing.
    x : the signal in SI (``unit``), e.g. metres when the source was in mm.
    unit : SI unit of ``x`` (``"m"``, ``"N"``, ...); ``""`` when the source
        carries no unit and none was given.
    source_format : ``"fluent"``, ``"syscoupling"``, ``"mechanical"``, ``"laser"``,
        ``"delimited"``, ``"synthetic"`` or ``"array"``.
    meta : channel name, original units and scale factors, solver step,
        duplicates removed, dropouts masked, ...
    path : file the trace was read from, if any.

    Examples
    --------
    >>> tr = Trace([0.0, 0.1, 0.2], [1.0, -0.5, 0.2], unit="m")
    >>> tr.dt, len(tr)
    (0.1, 3)
    """

    t: np.ndarray
    x: np.ndarray
    unit: str = ""
    source_format: str = "array"
    meta: dict[str, Any] = field(default_factory=dict)
    path: str | None = None

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        x = np.asarray(self.x, dtype=float)
        where = f"{self.path}: " if self.path else ""
        if t.ndim != 1 or x.ndim != 1 or t.shape != x.shape:
            raise RsmError(
                f"{where}trace needs 1-D t and x of equal length, got shapes "
                f"{t.shape} and {x.shape}"
            )
        if t.size < 3:
            raise RsmError(f"{where}trace has {t.size} samples; a decay needs at least 3")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
            raise RsmError(f"{where}trace contains NaN or infinite values; clean or mask them")
        if np.any(np.diff(t) <= 0):
            k = int(np.argmax(np.diff(t) <= 0))
            raise RsmError(
                f"{where}time must increase strictly; sample {k + 1} (t={t[k + 1]!r}) "
                f"follows t={t[k]!r}"
            )
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "x", x)

    def __len__(self) -> int:
        return int(self.t.size)

    @property
    def dt(self) -> float:
        """Median sampling step in seconds."""
        return float(np.median(np.diff(self.t)))

    @property
    def duration(self) -> float:
        """Record length in seconds."""
        return float(self.t[-1] - self.t[0])
