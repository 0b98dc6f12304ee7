"""Execution: every case of a campaign that is not done, each a Dask task.

Resuming. A case counts as done only when its status (written atomically by
:func:`drillstring.cfd.runner.run_case` after the solver ended) says ``done``; such a
case is never run again. Any other case runs from the start (the runner first removes
the results, logs and time folders an earlier, perhaps killed, run left), so a killed
campaign leaves nothing half-done counted as done. A failed case (diverged, crashed,
timed out) keeps its status with the solver's log tail; it runs again only with
``retry_failed``.

Where cases run. A local cluster bound to 127.0.0.1 by default (``jobs`` workers, one
thread each — the solver is serial), or any cluster given by its address (every worker
needs OpenFOAM and this package), as :mod:`drillstring.sweeps.runner` does.

Examples
--------
>>> print(RunSummary(done=3, failed=1, skipped=2, wall_s=61.0))
4 case(s) run in 61 s: 3 done, 1 failed; 2 skipped (done before, or failed without --retry-failed)
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from drillstring.cfd.folder import Campaign, read_status
from drillstring.errors import SimulationError


def run_one(case: str, timeout_s: float | None = None) -> dict:
    """Dask task: run one case from scratch — or one pipe-unit run (a folder with a
    ``unit.json``: its iteration, reusing its finished sub-cases); returns its status record.
    A solver failure is recorded by the runner, not raised. ``timeout_s`` bounds each
    OpenFOAM case."""
    from drillstring.cfd.resonance import UNIT_FILE, run_unit
    from drillstring.cfd.runner import run_case

    started = time.time()
    try:
        if (Path(case) / UNIT_FILE).is_file():
            run_unit(case, timeout_s=timeout_s)
        else:
            run_case(case, timeout_s=timeout_s)
    except SimulationError as exc:  # e.g. OpenFOAM missing on this worker
        return {"state": "failed", "reason": str(exc), "wall_time_s": time.time() - started}
    return read_status(case)


@dataclass(frozen=True)
class RunSummary:
    """What :func:`run_campaign` did: cases run and finished, failed, skipped."""

    done: int
    failed: int
    skipped: int
    wall_s: float

    def __str__(self) -> str:
        return (f"{self.done + self.failed} case(s) run in {self.wall_s:.0f} s: {self.done} done, "
                f"{self.failed} failed; {self.skipped} skipped (done before, or failed without "
                "--retry-failed)")


def run_campaign(
    folder: str | os.PathLike,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    retry_failed: bool = False,
    timeout_s: float | None = None,
    progress: bool = True,
    cases: list[str] | None = None,
) -> RunSummary:
    """Run every case of the campaign that is not done, each a Dask task.

    ``jobs`` workers on a local cluster (127.0.0.1; default: this machine's
    cores), or the cluster at ``scheduler`` (``tcp://host:8786``). ``cases``
    restricts the run to those case names. Holds ``campaign.lock`` so two runs
    never share a campaign.
    """
    from tqdm.auto import tqdm

    camp = Campaign.open(folder)
    if scheduler is None:
        from drillstring.cfd.runner import openfoam_environment

        openfoam_environment()  # one clear error here, not one per case
    table = camp.status()
    if cases is not None:
        unknown = sorted(set(cases) - set(table["case"]))
        if unknown:
            raise SimulationError(f"{folder}: no case(s) {unknown} in this campaign")
        table = table[table["case"].isin(cases)]
    todo = table[(table["state"] == "pending") | (retry_failed & (table["state"] == "failed"))]
    counts = {"done": 0, "failed": 0}
    started = time.time()
    with camp.lock():
        bar = tqdm(total=len(todo), desc="cfd run", unit="case", file=sys.stderr,
                   disable=not progress or not len(todo))
        try:
            for record in _execute([str(camp.case(c)) for c in todo["case"]], jobs, scheduler,
                                   timeout_s):
                counts["done" if record.get("state") == "done" else "failed"] += 1
                bar.update()
                bar.set_postfix(done=counts["done"], failed=counts["failed"])
        finally:
            bar.close()
    return RunSummary(counts["done"], counts["failed"], len(table) - len(todo),
                      time.time() - started)


def _execute(paths: list[str], jobs: int | None, scheduler: str | None,
             timeout_s: float | None) -> Iterator[dict]:
    """Yield each case's status record as it finishes."""
    if not paths:
        return
    from distributed import as_completed

    from drillstring.sweeps.runner import connect

    with connect(scheduler, workers=jobs if scheduler is None else None) as client:
        futures = {client.submit(run_one, p, timeout_s, pure=False,
                                 key=f"drillrsm-cfd-{Path(p).name}-{os.getpid()}"): p
                   for p in paths}
        for future in as_completed(futures):
            path = futures[future]
            try:
                record = future.result()
            except Exception as exc:  # the task itself died (worker lost, killed solver, ...)
                record = {"state": "failed", "error": f"{type(exc).__name__}: {exc}"}
            future.release()
            yield {"case": path, **record}
