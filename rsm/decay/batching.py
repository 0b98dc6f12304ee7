"""Many decay traces → one responses table, joined to the run sheet by run id.

Each finished trace is appended to a journal (``<output>.jsonl``, flushed and
synced) before the next starts, so an interrupted batch loses nothing; with
``resume=True`` the traces already in the journal are not analysed again —
unless the file (size, modification time) or the analysis options (method,
read options, window, peak count) differ from the journalled run, in which
case the trace is analysed again. The final table is written atomically. A
file that cannot be read or analysed becomes a row with its ``error`` and the batch goes on.

What is yours stays yours: ``resume`` never replaces an output that has no journal
beside it, a journal is discarded only with ``force`` (and a warning), an existing
plot is kept unless ``force``, and a run-sheet column named like a result column
(``zeta``, ``error``, ...) is refused rather than overwritten.

Run ids. With a mapping ``{run_id: path}`` the keys are the ids. With paths,
the id is taken from the path by ``match`` (a regex; its group ``run`` or its
first group, else the whole match), or is the file stem. The run sheet is read
by :class:`rsm.design.RunSheet` (its id column, the id normalisation that makes
``run_007.out`` match run ``7``, the check against its design file).
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import re
import warnings
from collections.abc import Iterable, Mapping
from pathlib import Path

import pandas as pd

from rsm.columns import refuse_reserved
from rsm.decay.analyze import analyze
from rsm.decay.readers import read
from rsm.decay.result import COLUMNS, DecayResult
from rsm.design.runsheet import RunSheet, normalise_id
from rsm.errors import RsmError
from rsm.fileio import write_text_atomic

#: result columns placed right after the run-sheet columns
FIRST = ("zeta", "zeta_percent", "f_n")
#: columns the batch writes itself: a run-sheet column with one of these names is refused
RESULT_COLUMNS = (*COLUMNS, "warnings", "error", "path")
#: The ``error`` of a run-sheet row no trace was given for (a subset was analysed).
NO_TRACE = "no trace file for this run"


def run_id(path: str, match: str | re.Pattern | None) -> str:
    """Run id of ``path`` (see the module docstring).

    Examples
    --------
    >>> run_id("/x/run_012-rfile.out", r"run_(\\d+)"), run_id("/x/case4.csv", None)
    ('12', 'case4')
    """
    if match is None:
        return normalise_id(Path(path).stem)
    m = re.search(match, str(path))
    if not m:
        pattern = match.pattern if isinstance(match, re.Pattern) else match
        raise RsmError(f"{path}: --match {pattern!r} does not match this path")
    if "run" in m.re.groupindex:
        return normalise_id(m.group("run"))
    return normalise_id(m.group(1) if m.re.groups else m.group(0))


def batch(
    traces: Iterable[str | os.PathLike] | Mapping[str, str | os.PathLike],
    method: str = "auto",
    output: str | os.PathLike | None = None,
    runs: pd.DataFrame | str | os.PathLike | None = None,
    match: str | None = None,
    run_column: str | None = None,
    resume: bool = False,
    force: bool = False,
    plots: str | os.PathLike | None = None,
    progress: bool = False,
    read_options: Mapping | None = None,
    jobs: int = 1,
    analyze_options: Mapping | None = None,
) -> pd.DataFrame:
    """Analyse every trace; one row per trace (and per run-sheet run without a trace).

    Parameters
    ----------
    traces : paths, or a mapping run id → path.
    method : estimator for :func:`rsm.decay.analyze`.
    output : CSV to write (with its ``.jsonl`` journal beside it).
    runs : run sheet (DataFrame or CSV path) to join on run id; its columns
        (factors, run order, ...) come first in the output.
    match, run_column : how run ids are found (module docstring).
    resume : skip traces already in the journal with the same file size,
        modification time and options; allows replacing ``output``.
    force : replace an existing ``output``.
    plots : folder for one diagnostic PNG per trace (with ``jobs=1`` drawn by a second
        process while the next traces are analysed).
    read_options : ``format``, ``time``, ``signal``, ``unit`` for :func:`rsm.decay.read`.
    jobs : worker processes; with ``jobs > 1`` traces are analysed in parallel by
        fresh interpreters with single-threaded BLAS (many small matrix
        factorisations on a shared machine are slower with BLAS threads).
    analyze_options : ``start``, ``end`` (s), ``n_peaks``, ``refine`` for
        :func:`rsm.decay.analyze`.

    Returns
    -------
    DataFrame: run id, run-sheet columns, ``zeta`` (fraction), ``f_n`` (Hz), the
    other :class:`DecayResult` columns, ``flags``, ``warnings``, ``error``, ``path``.
    Rows with a non-empty ``error`` failed. ``attrs["resumed"]`` counts traces
    taken from the journal, ``attrs["reanalysed"]`` journalled traces analysed
    again because their file or the options changed.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from rsm.decay import synthetic
    >>> tmp = tempfile.TemporaryDirectory()
    >>> folder = pathlib.Path(tmp.name)
    >>> tr = synthetic(zeta=0.04, f_n=4.5, dt=0.03, duration=6.0)
    >>> rows = "\\n".join(f"{a},{b}" for a, b in zip(tr.t, 1e3 * tr.x))
    >>> _ = (folder / "007.csv").write_text("t [s],x [mm]\\n" + rows)
    >>> _ = (folder / "009.csv").write_text("t,x\\n0,1\\n")
    >>> runs = pd.DataFrame({"run": [7, 8, 9], "tau": [2.0, 4.0, 6.0]})
    >>> table = batch(sorted(folder.glob("*.csv")), runs=runs)
    >>> table[["run", "tau", "zeta"]].round(4).values.tolist()
    [['7', 2.0, 0.04], ['8', 4.0, nan], ['9', 6.0, nan]]
    >>> table["error"].str.split(":").str[-1].tolist()
    ['', 'no trace file for this run', ' only 1 data rows; a decay trace needs many cycles']
    >>> tmp.cleanup()
    """
    items = _items(traces, _compile_match(match))
    sheet, id_col = _run_sheet(runs, run_column)
    ids = [rid for rid, _ in items]
    if sheet is not None and len(set(ids)) < len(ids):
        dup = sorted({r for r in ids if ids.count(r) > 1})
        raise RsmError(f"several traces map to run ids {dup}; tighten --match")
    out = Path(output) if output is not None else None
    journal = out.with_suffix(out.suffix + ".jsonl") if out is not None else None
    done = _claim_output(out, journal, resume, force)
    options = {"method": method, "read": dict(read_options or {}),
               "analyze": dict(analyze_options or {})}
    keys = [f"{rid}\t{path}" for rid, path in items]
    prints = {k: fingerprint(path, options) for k, (_, path) in zip(keys, items, strict=True)}
    rows = {k: done[k][1] for k in keys if k in done and done[k][0] == prints[k]}
    reanalysed = sum(1 for k in keys if k in done and k not in rows)
    todo = [(k, item) for k, item in zip(keys, items, strict=True) if k not in rows]
    task = (method, options["read"], options["analyze"], plots, force or resume)
    # the plotting process is forked before the progress bar starts its thread
    with _plotter(plots is not None and jobs <= 1 and len(todo) > 1) as plotter:
        bar = _progress(len(items), progress)
        bar.update(len(rows))
        for key, row in _run_all(todo, task, jobs, plotter):
            if journal is not None:
                _append(journal, key, prints[key], row)
            rows[key] = row
            bar.update(1)
        bar.close()
    table = _join(pd.DataFrame([rows[k] for k in keys]), sheet, id_col)
    table.attrs.update(resumed=len(keys) - len(todo), reanalysed=reanalysed)
    if out is not None:
        write_text_atomic(out, table.to_csv(index=False), force=True)
    return table


def _claim_output(out: Path | None, journal: Path | None, resume: bool, force: bool
                  ) -> dict[str, tuple[dict | None, dict]]:
    """Decide what may be replaced before anything is written; the journal entries to reuse.

    ``resume`` continues the batch whose journal is beside ``out`` (and only that:
    an ``out`` without a journal is some other file); a journal is discarded only
    with ``force``, never silently.
    """
    if out is None:
        return {}
    if out.is_dir():
        raise RsmError(f"{out} is a directory; give a file name for the responses table")
    has_journal = journal.exists()
    if out.exists() and not force and not (resume and has_journal):
        why = (f"there is no journal {journal.name} beside it, so it is not the output of an "
               "interrupted batch; " if resume else "")
        raise RsmError(f"{out} exists; {why}pass force=True (CLI: --force) to replace it"
                       + ("" if resume else " or resume=True (--resume) to continue the "
                          "batch that wrote it"))
    if resume:
        return _load_journal(journal)
    if has_journal:
        kept = len(_load_journal(journal))
        if not force:
            raise RsmError(
                f"{journal} holds {kept} analysed trace(s) of an earlier batch; pass "
                "resume=True (CLI: --resume) to continue it, or force=True (--force) to discard "
                "the journal and analyse everything again")
        warnings.warn(f"{journal}: discarded the journal of an earlier batch ({kept} "
                      "trace(s)) because of force=True (--force)", stacklevel=3)
        journal.unlink()
    return {}


def _compile_match(match: str | None) -> re.Pattern | None:
    if match is None:
        return None
    try:
        return re.compile(match)
    except re.error as exc:
        raise RsmError(f"--match {match!r} is not a valid regular expression: {exc}") from exc


def fingerprint(path: str, options: Mapping) -> dict:
    """What a journalled result depends on: the file's size and mtime (ns) and the options.

    A missing file has size and mtime ``None``, so it is re-tried once it appears.

    Examples
    --------
    >>> fingerprint("/no/such/file.csv", {"method": "auto"})
    {'size': None, 'mtime_ns': None, 'options': {'method': 'auto'}}
    """
    try:
        st = os.stat(path.split("\0")[0])
        size, mtime = st.st_size, st.st_mtime_ns
    except (OSError, ValueError):
        size = mtime = None
    return json.loads(json.dumps({"size": size, "mtime_ns": mtime, "options": options},
                                 default=str))


def _items(traces, match) -> list[tuple[str, str]]:
    if isinstance(traces, Mapping):
        items = [(normalise_id(k), os.fspath(v)) for k, v in traces.items()]
    else:
        items = []
        for p in traces:
            path = os.fspath(p)
            try:
                items.append((run_id(path, match), path))
            except RsmError as exc:
                items.append((f"?{Path(path).name}", f"{path}\0{exc}"))
    return items


def _run_sheet(runs, run_column):
    if runs is None:
        return None, run_column or "run"
    fix = "rename or drop that column (is this a responses table rather than a run sheet?)"
    if isinstance(runs, RunSheet):
        refuse_reserved([c for c in runs.frame.columns if c != runs.id_column], RESULT_COLUMNS,
                        runs.where, fix)
        sheet = runs
    elif isinstance(runs, pd.DataFrame):
        sheet = RunSheet.from_frame(runs, run_column=run_column, reserved=RESULT_COLUMNS,
                                    reserved_fix=fix)
    else:
        sheet = RunSheet.read(runs, run_column=run_column, reserved=RESULT_COLUMNS,
                              reserved_fix=fix)
    return sheet.frame, sheet.id_column


def _run_all(todo, task, jobs, plotter=None):
    """Yield ``(key, row)`` as traces finish, in-process or on ``jobs`` workers.

    With a ``plotter`` (a one-process pool, :func:`_plotter`) the traces are analysed here
    while that process draws the plots of the ones already analysed; a row is yielded once
    its plot is written, with the plot's warnings.
    """
    if plotter is not None:
        yield from _analyse_while_plotting(todo, task, plotter)
        return
    if jobs <= 1 or len(todo) < 2:
        for key, (rid, path) in todo:
            yield key, _one(rid, path, *task)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    saved = {v: os.environ.get(v) for v in _BLAS_THREADS}
    os.environ.update({v: "1" for v in _BLAS_THREADS})  # inherited by the spawned workers
    try:
        with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            futures = {pool.submit(_one, rid, path, *task): key for key, (rid, path) in todo}
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
    finally:
        for var, value in saved.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value


@contextlib.contextmanager
def _plotter(wanted: bool):
    """A one-process pool drawing the diagnostic plots beside the analysis, or ``None``.

    Drawing 78 PNGs cost more CPU than analysing the 78 traces; on a second core it costs
    no wall time. The process is forked (it inherits the loaded modules; a spawned one
    would import them again), so only where fork exists and while this process runs no
    other thread (a fork copies locks other threads may hold); otherwise ``None`` and the
    plots are drawn in-process after each analysis.
    """
    import multiprocessing
    import threading

    if not wanted or threading.active_count() > 1 \
            or "fork" not in multiprocessing.get_all_start_methods():
        yield None
        return
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        pool.submit(_warm_up)  # forks now; matplotlib loads there meanwhile
        try:
            yield pool
        except BaseException:  # interrupted or failed: the queued plots are not drawn
            pool.shutdown(wait=False, cancel_futures=True)
            raise


def _analyse_while_plotting(todo, task, pool):
    from concurrent.futures import FIRST_COMPLETED, wait

    *analysis, plots, force = task
    pending = {}

    def finished(fut):
        key, row, messages = pending.pop(fut)
        try:
            messages = messages + fut.result()
        except Exception as exc:  # a dead plotting process is a warning, as an unwritable plot
            messages = [*messages, f"plot not written: {type(exc).__name__}: {exc}"]
        row["warnings"] = " | ".join(messages)
        return key, row

    for key, (rid, path) in todo:
        row, res, messages = _analyse(rid, path, *analysis)
        if res is None:
            yield key, row
            continue
        png = Path(plots) / f"{rid}.png"
        pending[pool.submit(_plot_recorded, res, png, force)] = (key, row, messages)
        for fut in [f for f in pending if f.done()]:
            yield finished(fut)
    while pending:
        done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
        for fut in done:
            yield finished(fut)


def _plot_recorded(res, png: Path, force: bool) -> list[str]:
    """:func:`_plot` in the plotting process; its warnings as messages."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _plot(res, png, force)
    return [str(w.message) for w in caught]


_BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _one(rid: str, path: str, method: str, read_options: Mapping, analyze_options: Mapping,
         plots, force: bool) -> dict:
    row, res, messages = _analyse(rid, path, method, read_options, analyze_options)
    if res is not None and plots is not None:
        messages += _plot_recorded(res, Path(plots) / f"{rid}.png", force)
    row["warnings"] = " | ".join(messages)
    return row


def _analyse(rid: str, path: str, method: str, read_options: Mapping,
             analyze_options: Mapping) -> tuple[dict, DecayResult | None, list[str]]:
    """The row of one trace, its result (``None`` if it failed) and the warnings raised."""
    row = {"run": rid, "path": path.split("\0")[0], "error": "", "warnings": ""}
    if "\0" in path:
        row["error"] = path.split("\0", 1)[1]
        return row, None, []
    res = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            res = analyze(read(path, **read_options), method=method, **analyze_options)
            row.update(res.to_dict())
        except Exception as exc:  # a bad file must not stop the batch
            kind = "" if isinstance(exc, RsmError) else f"{type(exc).__name__}: "
            row["error"] = f"{kind}{exc}"
            res = None
    return row, res, [str(w.message) for w in caught]


def _plot(res, png: Path, force: bool) -> None:
    """The diagnostic PNG; a plot that cannot be written is a warning, not a failed analysis."""
    from rsm.decay.plotting import BATCH_DPI
    from rsm.fileio import write_bytes_atomic

    if png.exists() and not force:
        warnings.warn(f"{png} exists and was kept (pass --force to redraw it)", stacklevel=2)
        return
    try:
        write_bytes_atomic(png, _decay_figure().png(res, BATCH_DPI), force=force)
    except (RsmError, OSError) as exc:
        warnings.warn(f"plot {png} not written: {exc}", stacklevel=2)


def _warm_up() -> None:
    _decay_figure()


@functools.cache
def _decay_figure():
    """One diagnostic figure per process, redrawn for every trace (a new figure per trace
    made ``--plots`` ten times slower than the analysis)."""
    from rsm.decay.plotting import DecayFigure

    return DecayFigure()


def _append(journal: Path, key: str, stamp: dict, row: dict) -> None:
    clean = {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items()}
    journal.parent.mkdir(parents=True, exist_ok=True)
    with open(journal, "a", encoding="utf-8") as fh:
        fh.write(json.dumps({"key": key, "fingerprint": stamp, "row": clean}) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _load_journal(journal: Path) -> dict[str, tuple[dict | None, dict]]:
    """Key → (fingerprint, row); the last entry of a key wins (a re-analysis)."""
    done = {}
    if not journal.exists():
        return done
    for line in journal.read_text(encoding="utf-8").splitlines():
        try:
            entry = json.loads(line)
        except json.JSONDecodeError:
            continue  # a line cut by the interruption: that trace is analysed again
        if not (isinstance(entry, dict) and isinstance(entry.get("row"), dict)
                and isinstance(entry.get("key"), str)):
            continue  # not a journal entry: analysed again
        row = {k: (math.nan if v is None else v) for k, v in entry["row"].items()}
        done[entry["key"]] = (entry.get("fingerprint"), row)
    return done


def _join(results: pd.DataFrame, sheet: pd.DataFrame | None, id_col: str) -> pd.DataFrame:
    for col in RESULT_COLUMNS:
        if col not in results.columns:
            results[col] = math.nan if col not in ("flags", "warnings", "error") else ""
    results = results.rename(columns={"run": id_col})
    order = [*FIRST, *[c for c in COLUMNS if c not in FIRST], "warnings", "error", "path"]
    if sheet is None:
        return results[[id_col, *order]]
    known = set(sheet[id_col])
    orphan = ~results[id_col].isin(known) & (results["error"] == "")
    results.loc[orphan, "error"] = [f"run id {r!r} is not in the run sheet column {id_col!r}"
                                    for r in results.loc[orphan, id_col]]
    # Run-sheet order first (a left join keeps it), traces without a run after; integer
    # factor columns stay integers (nullable) when such extra rows leave them empty.
    merged = sheet.merge(results, on=id_col, how="left")
    extra = results[~results[id_col].isin(known)]
    if len(extra):
        ints = {c: "Int64" for c in sheet.columns if pd.api.types.is_integer_dtype(sheet[c])}
        merged = pd.concat([merged.astype(ints), extra], ignore_index=True)
    missing = merged["path"].isna()
    merged.loc[missing, "error"] = NO_TRACE
    merged[["flags", "warnings"]] = merged[["flags", "warnings"]].fillna("")
    lead = [id_col, *[c for c in sheet.columns if c != id_col]]
    return merged[[*lead, *[c for c in order if c not in lead]]]


class _NoBar:
    def update(self, _n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _progress(total: int, on: bool):
    if not on:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, unit="trace", desc="decay")
