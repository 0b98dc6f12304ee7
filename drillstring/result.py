"""Simulation results: named signals, metrics, Parquet/CSV files and plots.

Signals (column names of :meth:`SimulationResult.frame` and of saved files;
``{j}`` a joint 1…n−1 between elements j and j+1, ``{e}`` an element 1…n,
``{a|b}`` its top/bottom end point), all SI:

=============================== ======= =============================================
column                          unit    meaning (reference model section)
=============================== ======= =============================================
t                               s       time
hook_load                       N       top spring z force k_top·s_top,z (§Supports)
support_force_z                 N       total top support z force incl. the damper R1
wob                             N       bottom spring z force (weight on bit), body frame
top_speed                       rad/s   element 1 spin ω₁,z (imposed by the top drive)
top_angle                       rad     element 1 angle ψ₁
top_torque, top_torque_x/_y     N·m     torque the ideal speed source supplies (MSe1 flow)
tau, kappa, rho, v              SI      fluid inputs (Pa, Pa·s^n, kg/m³, m/s)
pulse_x, pulse_y                N       force pulse
bending_moment_j{j}_x/_y        N·m     elastic bending moment k_b·β (lower element axes)
bending_moment_j{j}             N·m     its magnitude √(x² + y²)
contact_force_e{e}_{a|b}        N       magnitude of the wall contact effort at the point
contact_force_e{e}_{a|b}_x/y/z  N       its components (the file plots ``_x`` of e11 a)
contact_impulse                 N·s     ∫|F| dt over all end points in the output interval
                                        ending at t, from the integrator's steps
contact_time                    s       time in contact in that interval, summed over points
contact_onsets                  1       end points entering contact in that interval
contact_peak                    N       largest contact force at a step end in that interval
dmin_e{e}, dmin_e{e}_y          m       fluid-model gap d_min,x and d_min,y (§Gap)
damping_e{e}, damping_e{e}_y    N·s/m   lateral fluid damper R_x, R_y (§Damping)
drag_e{e}                       N       axial drag F_a per element (§Drag)
position_e{e}_x/y/z             m       centre of mass (z = depth below the top)
angle_e{e}_x/y/z                rad     Cardan angles φ, θ, ψ (§Frames)
=============================== ======= =============================================

Saved files carry these units: Parquet as each field's ``unit`` metadata, CSV in a
``<stem>.units.json`` sidecar (:func:`units_path`); :func:`load_result` restores them
as :attr:`SimulationResult.units`.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from drillstring.errors import SimulationError
from drillstring.layout import ACC_IMPULSE, ACC_ONSETS, ACC_PEAK, ACC_TIME, unit_of
from drillstring.layout import CONTACT_TOTAL_NAMES as CONTACT_TOTALS
from rsm.jsontext import plain

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Signals :meth:`SimulationResult.plot` draws by default (the file's plots, ref. §Experiment).
DEFAULT_PLOTS = ("bending_moment_j13_x", "hook_load", "contact_force_e11_a_x", "dmin_e13",
                 "damping_e13", "top_speed")
_JOINT = re.compile(r"bending_moment_j(\d+)")
_CONTACT = re.compile(r"contact_force_e\d+_[ab]")
#: Start-up of the reference scenario (release under gravity, speed step, pulse at 0.1–0.2 s)
#: that the case-study and sweep metrics leave out: ``metrics(after=STARTUP_S)``, s.
STARTUP_S = 0.5
#: Format tag of the CSV units sidecar.
UNITS_FORMAT = "drillstring.units/1"
#: Result file formats by (lower-case) suffix.
FORMATS = {".parquet": "parquet", ".pq": "parquet", ".csv": "csv"}


def check_result_path(path: str | os.PathLike, force: bool = False) -> Path:
    """``path`` as a :class:`~pathlib.Path` if a result can be written there.

    Raises :class:`SimulationError` for an unknown suffix, or for an existing
    file unless ``force`` — before any simulation time is spent.

    >>> check_result_path("run.parquet").name
    'run.parquet'
    >>> check_result_path("run.txt")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    drillstring.errors.SimulationError: run.txt: unknown result format '.txt'; use .parquet, ...
    """
    p = Path(path)
    written = [p, units_path(p)] if _format(p) == "csv" else [p]
    for target in written:
        if target.exists() and not force:
            raise SimulationError(f"{target} exists; pass force=True (CLI: --force) to "
                                  "overwrite it")
    return p


def _format(p: Path) -> str:
    """``"parquet"`` or ``"csv"`` by the suffix of ``p``."""
    if p.suffix.lower() not in FORMATS:
        raise SimulationError(f"{p}: unknown result format {p.suffix!r}; use "
                              f"{', '.join(list(FORMATS)[:-1])} or {list(FORMATS)[-1]}")
    return FORMATS[p.suffix.lower()]


def units_path(path: str | os.PathLike) -> Path:
    """The units sidecar of a CSV result: ``{"format": ..., "units": {column: unit}}``.

    >>> units_path("out/run.csv").as_posix()
    'out/run.units.json'
    """
    p = Path(path)
    return p.with_name(f"{p.stem}.units.json")


def partial_path(path: str | os.PathLike) -> Path:
    """Where the partial result of a run that should have gone to ``path`` is saved.

    >>> partial_path("out/run.parquet").as_posix()
    'out/run.partial.parquet'
    """
    p = Path(path)
    return p.with_name(f"{p.stem}.partial{p.suffix}")


def _sampled_contacts(sig: pd.DataFrame, dt: np.ndarray) -> tuple[float, float, float, float]:
    """(onsets, time, impulse, peak) from sampled contact forces (results without totals)."""
    count = duration = impulse = peak = 0.0
    for col in sig.columns:
        if _CONTACT.fullmatch(col):
            f = sig[col].to_numpy()
            on = f > 0.0
            count += float(np.count_nonzero(on[1:] & ~on[:-1]) + int(on[0]))
            duration += float(np.sum(dt[on]))
            impulse += float(np.sum(f * dt))
            peak = max(peak, float(f.max()))
    return count, duration, impulse, peak


@dataclass
class SimulationResult:
    """Signals on the output grid ``t`` (s) plus the raw states and run statistics.

    ``signals`` is a DataFrame indexed like ``t``; ``states`` (rows = samples)
    and ``state_names`` are kept in memory but not saved. ``units`` maps ``t``
    and every signal column to its SI unit (default: :func:`unit_of`); saved
    files carry them and :func:`load_result` restores them.

    Examples
    --------
    >>> from drillstring import presets, simulate
    >>> res = simulate(presets.reference_2022(damping=10000.0, drag=None, buoyancy=False),
    ...                t_end=0.05, output_rate=200)
    >>> res.t.size, res.units["hook_load"], res.stats["method"]
    (11, 'N', 'rosw')

    A result can also be built from arrays (here the static loads of reference
    model §Checks 1: hook load 36,145.6 N, bottom reaction 6,313.1 N):

    >>> static = SimulationResult(np.array([0.0, 0.5, 1.0]),
    ...                           pd.DataFrame({"hook_load": [36145.6] * 3,
    ...                                         "wob": [6313.1] * 3}))
    >>> static["wob"].tolist()
    [6313.1, 6313.1, 6313.1]
    """

    t: np.ndarray
    signals: pd.DataFrame
    states: np.ndarray | None = None
    state_names: tuple[str, ...] = ()
    stats: dict[str, Any] = field(default_factory=dict)
    config: dict[str, Any] | None = None
    units: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        given = dict(self.units)
        self.units = {c: given.get(c) or unit_of(c) for c in ("t", *self.signals.columns)}

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        if name not in self.signals:
            raise SimulationError(f"no signal {name!r}; see SimulationResult.signals.columns")
        return self.signals[name].to_numpy()

    def __repr__(self) -> str:
        span = f"{self.t[0]:g}–{self.t[-1]:g} s" if self.t.size else "empty"
        return (f"SimulationResult({span}, {self.t.size} samples, "
                f"{self.signals.shape[1]} signals)")

    def __str__(self) -> str:
        """A summary block (run set-up, integration statistics, key signals), as ``print`` shows."""
        st, cfg = self.stats, self.config or {}
        span = self.t[-1] - self.t[0] if self.t.size else 0.0
        wall = st.get("wall_time")
        steps = st.get("steps")
        rows = [("Preset", cfg.get("preset", "?")), ("Method", st.get("method", "?")),
                ("Damping", _damping_label(cfg.get("models") or {})),
                ("rtol", f"{st['rtol']:g}" if "rtol" in st else "?"),
                ("Simulated", f"{self.t[0]:g} to {self.t[-1]:g} s" if self.t.size else "empty"),
                ("Samples", f"{self.t.size} x {self.signals.shape[1]} signals"),
                ("Steps", "?" if steps is None else
                 f"{steps} ({st.get('rejected', '?')} rejected)"),
                ("Wall time", "?" if wall is None else f"{wall:.3g} s"),
                ("Real-time factor", f"{span / wall:.3g}x" if wall and span > 0 else "?")]
        pairs = list(zip(rows[0::2], rows[1::2] + [("", "")]))
        key = max(len(k) for k, _ in rows) + 2
        left = max(len(str(v)) for (_, v), _ in pairs) + key + 3
        lines = []
        for (k1, v1), (k2, v2) in pairs:
            first = f"{k1 + ':':<{key}}{v1}"
            lines.append(f"{first:<{left}}{k2 + ':' if k2 else '':<{key}}{v2}".rstrip())
        width = max(64, *(len(x) for x in lines))
        lines = ["Drill-string simulation".center(width).rstrip(), "=" * width, *lines,
                 "-" * width]
        try:
            m = self.metrics()
        except (SimulationError, KeyError):
            m = {}
        if m:
            lines.append(f"{'':<22}{'mean':>12}{'std':>12}{'max |x|':>12}  unit")
            for name, label in (("hook_load", "Hook load"), ("wob", "Weight on bit")):
                peak = float(self.signals[name].abs().max())
                lines.append(f"{label:<22}{m[name + '_mean']:>12.6g}{m[name + '_std']:>12.6g}"
                             f"{peak:>12.6g}  {self.units[name]}")
        joints = [c for c in self.signals.columns if _JOINT.fullmatch(c)]
        if joints and self.t.size:
            peaks = self.signals[joints].abs().max()
            worst = str(peaks.idxmax())
            lines.append(f"{'Max |bending moment|':<46}{peaks.max():>12.6g}  "
                         f"{self.units[worst]} (joint {_JOINT.fullmatch(worst).group(1)})")
        if m:
            lines.append(f"{'Contact onsets':<22}{m['contact_count']:>12.0f}  (all end points; "
                         f"{m['contact_duration']:.3g} s in contact, peak "
                         f"{m['contact_peak']:.4g} N)")
        lines.append("=" * width)
        return "\n".join(lines)

    def frame(self, signals: Sequence[str] | None = None) -> pd.DataFrame:
        """DataFrame with a ``t`` column (s) and the chosen (default: all) signal columns.

        ``frame.attrs["units"]`` maps each column to its unit.

        >>> res = SimulationResult(np.array([0.0, 1.0]), pd.DataFrame({"hook_load": [1.0, 2.0],
        ...                                                            "wob": [3.0, 4.0]}))
        >>> f = res.frame(["wob"])
        >>> f.columns.tolist(), f.attrs["units"]
        (['t', 'wob'], {'t': 's', 'wob': 'N'})
        """
        cols = list(self.signals.columns) if signals is None else list(signals)
        missing = [c for c in cols if c not in self.signals]
        if missing:
            raise SimulationError(f"unknown signal(s) {missing}")
        out = self.signals[cols].copy()
        out.insert(0, "t", self.t)
        out = out.reset_index(drop=True)
        out.attrs["units"] = {c: self.units[c] for c in out.columns}
        return out

    def state(self, name: str) -> np.ndarray:
        """One raw state over time (names from :func:`drillstring.layout.build_layout`)."""
        if self.states is None or name not in self.state_names:
            raise SimulationError(f"no state {name!r} in this result")
        return self.states[:, self.state_names.index(name)]

    def metrics(self, after: float | None = None) -> dict[str, float]:
        """Case-study metrics over samples with t ≥ ``after`` (s; default: all).

        Bending moment (N·m, magnitude) per joint: ``bending_moment_j{j}_std``,
        ``_p2p``; contact over all end points: ``contact_count`` (onsets),
        ``contact_duration`` (s, summed over points), ``contact_impulse``
        (N·s, ∫|F| dt summed), ``contact_peak`` (N); ``hook_load_mean``/``_std``,
        ``wob_mean``/``_std`` (N). The contact metrics come from the per-interval
        totals of :data:`CONTACT_TOTALS` over the intervals after ``after`` when the
        result has them (simulate() adds them, from every integrator step, so they do
        not depend on the output rate), else from the sampled contact forces.

        >>> res = SimulationResult(np.linspace(0.0, 1.0, 5), pd.DataFrame({
        ...     "hook_load": [36000.0, 36200.0, 36000.0, 36200.0, 36000.0], "wob": [6313.1] * 5,
        ...     "contact_force_e11_a": [0.0, 50.0, 0.0, 0.0, 20.0]}))
        >>> m = res.metrics()
        >>> m["hook_load_mean"], m["wob_std"], m["contact_count"], m["contact_peak"]
        (36080.0, 0.0, 2.0, 50.0)
        >>> res.metrics(after=0.5)["contact_count"]
        1.0
        """
        mask = np.ones(self.t.size, bool) if after is None else self.t >= after
        if mask.sum() < 2:
            raise SimulationError(
                f"metrics(after={after}): fewer than 2 samples after that time "
                f"(result ends at {self.t[-1] if self.t.size else 0:g} s)")
        t = self.t[mask]
        sig = self.signals.loc[mask]
        out: dict[str, float] = {}
        for col in sig.columns:
            if _JOINT.fullmatch(col):
                x = sig[col].to_numpy()
                out[f"{col}_std"] = float(np.std(x))
                out[f"{col}_p2p"] = float(np.ptp(x))
        if all(c in sig for c in CONTACT_TOTALS):
            # the intervals (t_k−1, t_k] that lie after ``after``
            keep = np.append(False, mask[:-1]) if after is not None else np.ones(mask.size, bool)
            tot = self.signals.loc[keep, list(CONTACT_TOTALS)].to_numpy()
            sums = tot.sum(axis=0)
            impulse, duration = float(sums[ACC_IMPULSE]), float(sums[ACC_TIME])
            count = float(sums[ACC_ONSETS])
            peak = float(tot[:, ACC_PEAK].max()) if tot.shape[0] else 0.0
        else:
            count, duration, impulse, peak = _sampled_contacts(sig, np.gradient(t))
        out.update(contact_count=count, contact_duration=duration, contact_impulse=impulse,
                   contact_peak=peak)
        for name in ("hook_load", "wob"):
            x = sig[name].to_numpy()
            out[f"{name}_mean"] = float(np.mean(x))
            out[f"{name}_std"] = float(np.std(x))
        return out

    def save(self, path: str | os.PathLike, force: bool = False) -> Path:
        """Write ``.parquet`` or ``.csv`` (by extension) atomically; refuses to overwrite.

        Each column's SI unit is saved with it: as the ``unit`` field metadata
        in Parquet (which also carries the run statistics and config as JSON
        metadata), and for CSV in the sidecar :func:`units_path`
        (``run.csv`` → ``run.units.json``). Returns the path written.

        >>> import tempfile
        >>> res = SimulationResult(np.array([0.0, 1.0]), pd.DataFrame({"wob": [6313.1, 6300.0]}))
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = res.save(f"{d}/run.csv")
        ...     sorted(p.name for p in path.parent.iterdir())
        ['run.csv', 'run.units.json']
        """
        from rsm.fileio import write_bytes_atomic, write_files_atomic

        p = check_result_path(path, force=force)
        if _format(p) == "csv":
            frame = self.frame()
            units = json.dumps({"format": UNITS_FORMAT, "units": frame.attrs["units"]},
                               indent=1, ensure_ascii=False)
            # the table and its units sidecar: both or neither
            return _wrap(lambda: write_files_atomic(
                {p: frame.to_csv(index=False), units_path(p): units + "\n"}, force=force)[0])
        import io

        import pyarrow as pa
        import pyarrow.parquet as pq

        # Arrow columns straight from the arrays: through a DataFrame with the units in its
        # attrs, pandas deep-copies those attrs at every column it hands over (0.11 s of
        # CPU for the 500 columns of a 30 s run, against 4 ms this way).
        names = ["t", *self.signals.columns]
        columns = [pa.array(np.asarray(self.t)),
                   *(pa.array(self.signals[c].to_numpy()) for c in self.signals.columns)]
        meta = {b"drillstring": json.dumps(
            {"stats": plain(self.stats), "config": self.config}).encode()}
        schema = pa.schema([pa.field(n, col.type, metadata={b"unit": self.units[n].encode()})
                            for n, col in zip(names, columns)], metadata=meta)
        table = pa.Table.from_arrays(columns, schema=schema)
        buf = io.BytesIO()
        pq.write_table(table, buf)
        return _wrap(lambda: write_bytes_atomic(p, buf.getvalue(), force=force))

    def plot(self, signals: Sequence[str] | None = None, path: str | os.PathLike | None = None,
             after: float = 0.0, force: bool = False) -> Figure:
        """One panel per signal against time (default: the file's plots, ref. model §Experiment).

        The figure is a plain :class:`matplotlib.figure.Figure` (no pyplot, the
        session's backend is left alone). With ``path`` it is also written as PNG
        atomically; an existing file is replaced only with ``force``.
        ``after`` (s) hides the start-up transient.

        >>> res = SimulationResult(np.array([0.0, 1.0]), pd.DataFrame({"hook_load": [1.0, 2.0]}))
        >>> fig = res.plot(["hook_load"])
        >>> [ax.get_ylabel() for ax in fig.axes]
        ['hook_load [N]']
        """
        from matplotlib.figure import Figure

        from rsm.fileio import write_figure

        names = [s for s in (signals or DEFAULT_PLOTS) if s in self.signals]
        if not names:
            raise SimulationError(f"none of the signals {signals} are in this result; see "
                                  "SimulationResult.signals.columns")
        fig = Figure(figsize=(8, 2.2 * len(names)))
        axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)
        mask = self.t >= after
        for ax, name in zip(axes[:, 0], names):
            ax.plot(self.t[mask], self.signals[name].to_numpy()[mask], lw=0.8)
            ax.set_ylabel(f"{name} [{self.units[name]}]", fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        if path is not None:
            _wrap(lambda: write_figure(fig, path, force=force))
        return fig


def _damping_label(models: Mapping[str, Any]) -> str:
    """``fixed R = 10000 N·s/m``, ``zeta 17.35 %`` or the model's name, from ``config.models``."""
    kind, value = models.get("damping"), models.get("damping_value")
    if kind == "fixed":
        return f"fixed R = {value:g} N·s/m"
    if kind == "zeta":
        return f"fixed ζ = {value:g} %"
    model = models.get("damping_model")
    if kind == "model":
        return f"model {model.get('response', '?') if isinstance(model, Mapping) else model}"
    return "?"


def _wrap(write: Callable[[], Path]) -> Path:
    from rsm.errors import RsmError

    try:
        return write()
    except RsmError as exc:
        raise SimulationError(str(exc)) from exc


def load_result(path: str | os.PathLike) -> SimulationResult:
    """Read a result written by :meth:`SimulationResult.save` (states are not stored).

    Units, run statistics and config come back from the file (the CSV units from
    its sidecar; without one, the documented units of :func:`unit_of`).

    >>> import tempfile
    >>> res = SimulationResult(np.array([0.0, 1.0]), pd.DataFrame({"top_speed": [0.0, 10.02]}),
    ...                        stats={"method": "rosw"})
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = load_result(res.save(f"{d}/run.parquet"))
    >>> back["top_speed"].tolist(), back.units, back.stats
    ([0.0, 10.02], {'t': 's', 'top_speed': 'rad/s'}, {'method': 'rosw'})
    """
    p = Path(path)
    if not p.exists():
        raise SimulationError(f"{p}: result file not found")
    stats, config, units = {}, None, {}
    if _format(p) == "csv":
        frame = pd.read_csv(p)
        sidecar = units_path(p)
        if sidecar.exists():
            units = _read_units(sidecar)
    else:
        import pyarrow.parquet as pq

        table = pq.read_table(p)
        meta = (table.schema.metadata or {}).get(b"drillstring")
        if meta:
            info = json.loads(meta)
            stats, config = info.get("stats", {}), info.get("config")
        units = {f.name: f.metadata[b"unit"].decode() for f in table.schema
                 if f.metadata and b"unit" in f.metadata}
        frame = table.to_pandas()
    if "t" not in frame:
        raise SimulationError(f"{p}: no 't' column; not a drillstring result")
    t = frame.pop("t").to_numpy()
    frame.attrs.clear()
    return SimulationResult(t, frame, stats=stats, config=config, units=units)


def _read_units(path: Path) -> dict[str, str]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise SimulationError(f"{path}: unreadable units file ({exc}); delete it to fall back "
                              "to the documented units") from exc
    if not isinstance(data, dict) or data.get("format") != UNITS_FORMAT or not isinstance(
            data.get("units"), dict):
        raise SimulationError(f"{path}: not a {UNITS_FORMAT} file (an object with 'format' "
                              "and 'units')")
    return {str(k): str(v) for k, v in data["units"].items()}
