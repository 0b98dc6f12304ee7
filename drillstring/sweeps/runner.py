"""Run a sweep: points as tasks on ``dask.distributed``, each stored the moment it finishes.

Schedulers
----------
``None`` or ``"processes"``
    A :class:`distributed.LocalCluster` of worker processes (one thread each,
    as many as this machine has cores unless ``workers`` says otherwise),
    bound to 127.0.0.1 only — nothing listens on another interface.
``"tcp://host:8786"`` (``tcp``, ``tls``, ``ws``, ``wss`` or ``ucx``)
    An existing cluster. Connecting to another machine is only ever done
    when its address is given explicitly. The address is checked and the
    connection made (waiting at most ``connect_timeout`` s) before the store
    is created, so a wrong address leaves nothing behind.
``"serial"``
    Every point in this process, one after the other (no Dask): for debugging
    and as the baseline of ``bench/sweep.py``.
a :class:`distributed.Client`
    Used as is and left open.
"""

from __future__ import annotations

import contextlib
import logging
import os
import secrets
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from drillstring.errors import SimulationError
from drillstring.sweeps.grid import Point, combine, grid_points, parse_grid, sample_points

if TYPE_CHECKING:  # pandas and the store load when a sweep runs, not on `import drillstring`
    import pandas as pd

    from drillstring.sweeps.store import SweepStore

LOOPBACK = "127.0.0.1"
#: Address schemes of dask.distributed's comms.
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
#: Rows of ``frame`` that ``print(SweepResult)`` shows.
ROWS_SHOWN = 5
#: Default wait for an existing scheduler, s.
CONNECT_TIMEOUT = 10.0


@dataclass(frozen=True)
class SweepSummary:
    """How a sweep went: points that ran and succeeded, ran and failed, were already stored."""

    succeeded: int
    failed: int
    skipped: int

    @property
    def total(self) -> int:
        return self.succeeded + self.failed + self.skipped

    def __str__(self) -> str:
        return (f"{self.total} points: {self.succeeded} succeeded, {self.failed} failed, "
                f"{self.skipped} skipped (already in the store)")


@dataclass(frozen=True, repr=False)
class SweepResult:
    """The outcome of :func:`sweep`.

    ``frame`` has one row per requested point in the order given: ``point_id``,
    ``status`` (``ok``/``failed``), the swept parameters, the metrics, ``error``,
    ``elapsed_s`` (s) and ``worker``. ``store`` is the :class:`SweepStore`;
    ``parameters`` names the swept parameters (columns of ``frame``).
    ``print(result)`` shows the store, the counts, the parameters, the metric
    names and the first rows; ``repr`` is one line.
    """

    frame: pd.DataFrame
    summary: SweepSummary
    store: SweepStore
    parameters: tuple[str, ...] = ()

    @property
    def metrics(self) -> list[str]:
        """The metric columns of ``frame``."""
        from drillstring.sweeps.store import RECORD_COLUMNS

        return [c for c in self.frame.columns if c not in RECORD_COLUMNS
                and c not in self.parameters]

    def __repr__(self) -> str:
        s = self.summary
        return (f"<SweepResult {str(self.store.path)!r}: {s.succeeded} succeeded, {s.failed} "
                f"failed, {s.skipped} skipped; parameters {list(self.parameters)}>")

    def __str__(self) -> str:
        metrics = self.metrics
        shown = [c for c in ("status", *self.parameters, *metrics[:4]) if c in self.frame]
        more = f", first 4 of {len(metrics)} metrics" if len(metrics) > 4 else ""
        head = self.frame[shown].head(ROWS_SHOWN).to_string(
            index=False, float_format=lambda v: f"{v:.6g}")
        lines = [f"Sweep store {self.store.path}", f"  {self.summary}",
                 f"  parameters: {', '.join(self.parameters) or '(none)'}",
                 f"  metrics ({len(metrics)}): {', '.join(metrics[:8])}"
                 + (", ..." if len(metrics) > 8 else ""),
                 f"first {min(ROWS_SHOWN, len(self.frame))} of {len(self.frame)} rows{more}:",
                 head]
        return "\n".join(lines)


def default_workers() -> int:
    """Worker processes for a local cluster: the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def check_address(scheduler: str) -> str:
    """``scheduler`` if it is a ``scheme://host[:port]`` Dask address, else a SimulationError.

    Examples
    --------
    >>> check_address("tcp://127.0.0.1:8786")
    'tcp://127.0.0.1:8786'
    >>> check_address("notaurl")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    drillstring.errors.SimulationError: scheduler 'notaurl' is not understood; ...
    """
    from urllib.parse import urlsplit

    usage = (f"scheduler {scheduler!r} is not understood; use None/'processes' (local "
             "cluster), 'serial', or a scheduler address such as tcp://127.0.0.1:8786")
    if not (isinstance(scheduler, str) and "://" in scheduler):
        raise SimulationError(usage)
    parts = urlsplit(scheduler)
    try:
        port = parts.port
    except ValueError:
        port = -1
    if parts.scheme not in SCHEMES or not parts.hostname or port == -1 or parts.path \
            or parts.query or parts.fragment:
        raise SimulationError(f"{usage} (scheme one of {', '.join(SCHEMES)}, a host, an "
                              "optional port 0-65535, nothing after it)")
    return scheduler


def open_client(scheduler: str, workers: int | None = None,
                timeout: float = CONNECT_TIMEOUT) -> Any:
    """A ``distributed.Client`` connected to the scheduler at ``scheduler`` (the caller closes it).

    Waits at most ``timeout`` s; any failure is a SimulationError naming the address.
    """
    from distributed import Client

    check_address(scheduler)
    if workers is not None:
        raise SimulationError(
            f"workers={workers} applies to a local cluster only; the cluster at {scheduler} "
            "has its own workers"
        )
    if not timeout > 0:
        raise SimulationError(f"connect timeout must be positive (s), got {timeout}")
    try:
        return Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SimulationError(
            f"could not connect to the Dask scheduler at {scheduler} within {timeout:g} s: "
            f"{exc}; check the address and that `dask scheduler` is running there, or omit "
            "it for a local cluster"
        ) from exc


@contextlib.contextmanager
def connect(scheduler: Any = None, workers: int | None = None,
            timeout: float = CONNECT_TIMEOUT) -> Iterator[Any]:
    """A ``distributed.Client`` for ``scheduler`` (see the module docs), closed afterwards."""
    from distributed import Client, LocalCluster

    if isinstance(scheduler, Client):
        yield scheduler
        return
    if scheduler in (None, "processes"):
        n = default_workers() if workers is None else int(workers)
        if n < 1:
            raise SimulationError(f"workers must be at least 1, got {n}")
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host=LOOPBACK,
                          dashboard_address=f"{LOOPBACK}:0", silence_logs=logging.ERROR) as cluster:
            with Client(cluster) as client:
                yield client
        return
    with open_client(scheduler, workers, timeout) as client:
        yield client


def _record(key: str, params: Point, config: Any, out: Mapping[str, Any]) -> dict[str, Any]:
    from drillstring.sweeps.store import config_dict

    return {"point_id": key, "params": params, "config": config_dict(config), **out}


def _save(store: SweepStore, record: dict[str, Any]) -> str:
    try:
        store.write_point(record, record.get("series"))
    except SimulationError as exc:  # e.g. a reserved metric name: keep the point, as a failure
        record.update(status="failed", metrics={}, series=None, error=str(exc))
        store.write_point(record)
    return record["status"]


def run_points(
    todo: Sequence[tuple[str, Point, Any]],
    store: SweepStore,
    point: Callable,
    scheduler: Any = None,
    workers: int | None = None,
    series: bool = False,
    progress: bool = True,
) -> tuple[int, int]:
    """Run ``(key, params, config)`` items; store each as it finishes. Returns (ok, failed)."""
    from tqdm.auto import tqdm

    from drillstring.sweeps.points import execute_point

    counts = {"ok": 0, "failed": 0}
    bar = tqdm(total=len(todo), desc="sweep", unit="point", disable=not progress or not todo,
               file=sys.stderr)
    try:
        if not todo:
            return 0, 0
        if scheduler == "serial":
            for key, params, config in todo:
                out = execute_point(point, config, series)
                counts[_save(store, _record(key, params, config, out))] += 1
                bar.update()
            return counts["ok"], counts["failed"]
        with connect(scheduler, workers) as client:
            if progress:
                _announce(client, bar)
            run_token = secrets.token_hex(4)
            futures = {}
            for key, params, config in todo:
                try:
                    future = client.submit(execute_point, point, config, series, pure=False,
                                           key=f"drillrsm-point-{key[:16]}-{run_token}")
                except Exception as exc:  # cannot be shipped (e.g. a closure in the config)
                    out = {"status": "failed", "metrics": {}, "series": None, "elapsed_s": None,
                           "worker": None, "error": f"not sent to Dask: {type(exc).__name__}: "
                           f"{exc}; give models as rsm.ResponseModel or JSON paths"}
                    counts[_save(store, _record(key, params, config, out))] += 1
                    bar.update()
                    continue
                futures[future] = (key, params, config)
            from distributed import as_completed

            for future in as_completed(futures):
                key, params, config = futures.pop(future)
                try:
                    out = future.result()
                except Exception as exc:  # the task itself died (worker lost, unpicklable…)
                    out = {"status": "failed", "metrics": {}, "series": None,
                           "error": f"{type(exc).__name__}: {exc}", "elapsed_s": None,
                           "worker": None}
                counts[_save(store, _record(key, params, config, out))] += 1
                future.release()
                bar.update()
        return counts["ok"], counts["failed"]
    finally:
        bar.close()
        store.write_index()


def _announce(client: Any, bar: Any) -> None:
    info = client.scheduler_info()
    where = client.scheduler.address
    n = len(info.get("workers", {}))
    link = client.dashboard_link if "dashboard" in info.get("services", {}) else None
    bar.write(f"sweep: Dask scheduler {where}, {n} worker(s)"
              + (f", dashboard {link}" if link else ""), file=sys.stderr)


def _apply_mapping(base: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(overrides) - set(base))
    if unknown:
        raise SimulationError(
            f"sweep parameter(s) {unknown} are not in the configuration; it has {sorted(base)}"
        )
    return {**base, **overrides}


def default_apply(config: Any) -> Callable[[Any, Mapping[str, Any]], Any]:
    if isinstance(config, Mapping):
        return _apply_mapping
    from drillstring.config import apply_overrides

    return apply_overrides


def plan_points(
    grid: Mapping[str, Sequence] | str | Sequence[str] | None = None,
    samples: Sequence[Point] | Mapping[str, Any] | None = None,
    points: Sequence[Point] | None = None,
) -> list[Point]:
    """The list of override mappings a sweep runs (see :func:`sweep`)."""
    if isinstance(grid, str) or (isinstance(grid, Sequence) and grid
                                 and all(isinstance(g, str) for g in grid)):
        grid = parse_grid(grid)
    gridded = grid_points(grid) if grid else None
    if isinstance(samples, Mapping):
        samples = sample_points(samples["ranges"], int(samples["n"]),
                                samples.get("method", "lhs"), int(samples.get("seed", 0)))
    planned = combine(gridded, list(samples) if samples else None)
    if points is not None:
        planned = [{**p, **q} for p in planned for q in points]
    return planned or [{}]


def sweep(
    config: Any,
    grid: Mapping[str, Sequence] | str | Sequence[str] | None = None,
    samples: Sequence[Point] | Mapping[str, Any] | None = None,
    *,
    store: str | os.PathLike,
    points: Sequence[Point] | None = None,
    point: Callable | None = None,
    scheduler: Any = None,
    workers: int | None = None,
    resume: bool = True,
    force: bool = False,
    series: bool = False,
    apply: Callable[[Any, Mapping[str, Any]], Any] | None = None,
    progress: bool = True,
    connect_timeout: float = CONNECT_TIMEOUT,
) -> SweepResult:
    """Run ``config`` at many parameter points on Dask and keep every result in ``store``.

    Parameters
    ----------
    config:
        The base configuration (a :class:`drillstring.StringConfig`, or a plain
        mapping of parameters for a custom ``point`` function).
    grid:
        ``{name: values}``, or a spec such as ``"rpm=30:120:10,rho=1000,1200"``
        (see :func:`drillstring.sweeps.grid.parse_grid`); the full factorial runs.
    samples:
        Extra points combined with every grid point: a list of mappings, or
        ``{"ranges": {name: (low, high)}, "n": N, "method": "lhs"|"random", "seed": S}``.
    store:
        Directory of the Parquet store (see :mod:`drillstring.sweeps.store`).
    points:
        Explicit override mappings, combined with every grid/sample point.
    point:
        ``config -> metrics`` (picklable); default
        :func:`~drillstring.sweeps.points.default_point` (the simulator, metrics after the
        start-up).
    scheduler, workers:
        Where to run (see :mod:`drillstring.sweeps.runner`); ``workers`` sizes a local cluster.
        An address is checked and connected to before ``store`` is created.
    connect_timeout:
        Longest wait for the scheduler at an address, s (default 10).
    resume:
        Skip points already stored as succeeded (failed ones run again). With
        ``resume=False`` every point runs again; stored results are then only
        replaced when ``force`` is true.
    series:
        Also store each point's time series (``store.series(point_id)``).
    apply:
        ``(config, overrides) -> config``; default
        :func:`drillstring.config.apply_overrides` (for a mapping config: a checked merge).

    Examples
    --------
    >>> import tempfile
    >>> from drillstring.sweeps.runner import sweep
    >>> def static_stretch(c):  # fixed-free bar under its own weight: w L^2 / (2 E A)
    ...     return {"stretch_m": c["w"] * c["L"] ** 2 / (2 * c["EA"])}
    >>> res = sweep({"w": 175.48, "L": 205.04, "EA": 4.837e8}, grid="L=100,205.04",
    ...             point=static_stretch, store=tempfile.mkdtemp() + "/s", scheduler="serial",
    ...             progress=False)
    >>> print(res.summary)
    2 points: 2 succeeded, 0 failed, 0 skipped (already in the store)
    >>> round(float(res.frame["stretch_m"].iloc[1]) * 1000, 3)  # mm (simulation-notes §5.3)
    7.626
    """
    from drillstring.sweeps.points import check_window, default_point

    apply = default_apply(config) if apply is None else apply
    planned = [(params, apply(config, params)) for params in plan_points(grid, samples, points)]
    if point is None:
        check_window(planned)
    point = default_point() if point is None else point
    return run_planned(planned, store=store, point=point, scheduler=scheduler, workers=workers,
                       resume=resume, force=force, series=series, progress=progress,
                       connect_timeout=connect_timeout)


def run_planned(
    planned: Sequence[tuple[Point, Any]],
    *,
    store: str | os.PathLike,
    point: Callable,
    scheduler: Any = None,
    workers: int | None = None,
    resume: bool = True,
    force: bool = False,
    series: bool = False,
    progress: bool = True,
    connect_timeout: float = CONNECT_TIMEOUT,
) -> SweepResult:
    """Run ``(params, config)`` pairs (``params`` is what the store records about each point).

    The engine under :func:`sweep` and :func:`drillstring.sweeps.uncertainty.propagate`;
    the keyword arguments mean what they mean there.
    """
    from drillstring.sweeps.points import point_identity

    remote = None
    if isinstance(scheduler, str) and scheduler not in ("serial", "processes"):
        remote = open_client(scheduler, workers, connect_timeout)  # before the store exists
    elif not (scheduler is None or isinstance(scheduler, str) or _is_client(scheduler)):
        check_address(scheduler)
    try:
        return _run_in_store(planned, store, point_identity(point), point,
                             scheduler if remote is None else remote,
                             None if remote is not None else workers, resume, force, series,
                             progress)
    finally:
        if remote is not None:
            remote.close()


def _is_client(obj: Any) -> bool:
    from distributed import Client

    return isinstance(obj, Client)


def _run_in_store(planned, store, identity, point, scheduler, workers, resume, force, series,
                  progress) -> SweepResult:
    from drillstring.sweeps.store import SweepStore

    the_store = SweepStore(store, identity)
    with the_store.lock():
        return _run_locked(the_store, planned, point, scheduler, workers, resume, force, series,
                           progress)


def _run_locked(the_store, planned, point, scheduler, workers, resume, force, series,
                progress) -> SweepResult:
    from drillstring.sweeps.store import config_key

    wanted: dict[str, tuple[Point, Any]] = {}
    for params, cfg in planned:
        wanted.setdefault(config_key(cfg), (params, cfg))
    ok_keys = the_store.keys("ok")
    if not resume and not force:
        stored = sorted(set(wanted) & the_store.keys())
        if stored:
            raise SimulationError(
                f"{the_store.path}: {len(stored)} of these points are already stored; resume "
                "to skip them, or pass force=True (CLI: --no-resume --force) to recompute them"
            )
    todo = [(k, p, c) for k, (p, c) in wanted.items() if not (resume and k in ok_keys)]
    ok, failed = run_points(todo, the_store, point, scheduler, workers, series, progress)
    frame = the_store.frame().set_index("point_id").loc[list(wanted)].reset_index()
    parameters = tuple(dict.fromkeys(name for params, _ in planned for name in params))
    return SweepResult(frame, SweepSummary(ok, failed, len(wanted) - len(todo)), the_store,
                       parameters)
