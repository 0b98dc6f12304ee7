"""The :class:`Design` object: coded points in standard order, blocks, run order, metadata.

A design keeps its points in *standard order* (Yates order inside each
building block: the first factor changes fastest) and the run order beside it,
exactly as Design-Expert and R ``rsm`` show ``std.order`` next to ``run.order``.
Randomisation permutes runs within each block, from a recorded seed, so the
same seed always gives the same run sheet.

On disk a design is two files written together: the run sheet CSV a person
executes (``runs.csv``: std_order, run_order, block, one column per factor in
actual units) and ``runs.design.json`` with everything needed to restore the
object exactly (factors with units, kind, alpha, generators, centre points,
seed, the coded points and the library version).

Examples
--------
>>> import rsm
>>> d = rsm.factorial([rsm.Factor("tau", 0, 10, "Pa"), rsm.Factor("v", 0, 1.5, "m/s")],
...                   randomize=False)
>>> d.to_frame()
   std_order  run_order  block   tau    v
0          1          1      1   0.0  0.0
1          2          2      1  10.0  0.0
2          3          3      1   0.0  1.5
3          4          4      1  10.0  1.5
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
import pandas as pd

from rsm.columns import ORDER_COLUMNS, csv_columns, refuse_duplicates, refuse_reserved
from rsm.design.generators import alias_list
from rsm.errors import RsmError
from rsm.factors import Factor, check_factors, to_actual, to_coded
from rsm.fileio import open_input, read_input_text, write_files_atomic
from rsm.limits import check_size
from rsm.numbers import seed_number, whole_number
from rsm.version import __version__

#: Identifier of the ``.design.json`` format.
FORMAT = "drillrsm.design/1"


@dataclass(frozen=True, eq=False)
class Design:
    """An experimental design in coded units with its run order and metadata.

    Attributes
    ----------
    factors:
        The factors (names, ranges, units), in column order.
    coded:
        (n, k) coded points in standard order (row ``i`` is std order ``i + 1``).
    block:
        (n,) block number of each run, starting at 1.
    run_order:
        (n,) run number (1..n) of each standard-order row.
    kind:
        ``"box-behnken"``, ``"central-composite"``, ``"factorial"`` or ``"optimal"``.
    alpha:
        Axial distance used by a central composite design (coded units), else ``None``.
    generators:
        Fractional-factorial generators, e.g. ``"v=dmin*tau*kappa*rho"``, else ``None``.
    resolution:
        Resolution of a fractional two-level cube, else ``None``.
    center_points:
        Number of centre runs in each block.
    seed:
        Seed of the randomisation (``None`` when the run order is the standard order).
    info:
        Kind-specific facts (JSON-able): face type, alpha name, optimality
        criterion and efficiencies, the model an optimal design was built for.
    """

    factors: tuple[Factor, ...]
    coded: np.ndarray
    block: np.ndarray
    run_order: np.ndarray
    kind: str
    alpha: float | None = None
    generators: str | None = None
    resolution: int | None = None
    center_points: tuple[int, ...] = ()
    seed: int | None = None
    info: dict = field(default_factory=dict)
    version: str = ""

    def __post_init__(self) -> None:
        factors = check_factors(self.factors)
        refuse_reserved([f.name for f in factors], ORDER_COLUMNS, "design factors",
                        "rename the factor")
        coded = np.array(self.coded, dtype=float, copy=True)
        if coded.ndim != 2 or coded.shape[1] != len(factors):
            raise RsmError(
                f"design points must be an (n, {len(factors)}) array, got shape {coded.shape}"
            )
        block = np.array(self.block, dtype=int, copy=True)
        run_order = np.array(self.run_order, dtype=int, copy=True)
        n = coded.shape[0]
        if block.shape != (n,) or run_order.shape != (n,):
            raise RsmError(f"block and run_order need one entry per run ({n})")
        if sorted(run_order.tolist()) != list(range(1, n + 1)):
            raise RsmError("run_order must be a permutation of 1..n")
        for arr in (coded, block, run_order):
            arr.setflags(write=False)
        object.__setattr__(self, "factors", factors)
        object.__setattr__(self, "coded", coded)
        object.__setattr__(self, "block", block)
        object.__setattr__(self, "run_order", run_order)
        object.__setattr__(self, "center_points", tuple(int(c) for c in self.center_points))
        if not self.version:
            object.__setattr__(self, "version", __version__)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.factors)

    @property
    def n_runs(self) -> int:
        return int(self.coded.shape[0])

    @property
    def n_blocks(self) -> int:
        return int(np.unique(self.block).size)

    @property
    def actual(self) -> np.ndarray:
        """(n, k) points in actual units, standard order."""
        return to_actual(self.factors, self.coded)

    @property
    def aliases(self) -> list[str]:
        """Alias chains of a fractional two-level cube (empty for a full cube)."""
        if not self.generators:
            return []
        return alias_list(self.generators, self.names)

    def to_frame(self, coded: bool = False) -> pd.DataFrame:
        """The run sheet in run order: std_order, run_order, block, one column per factor.

        ``coded=True`` gives coded units (-1/+1 at the factor limits), else actual units.
        """
        values = self.coded if coded else self.actual
        frame = pd.DataFrame(
            {
                "std_order": np.arange(1, self.n_runs + 1),
                "run_order": self.run_order,
                "block": self.block,
            }
        )
        for j, name in enumerate(self.names):
            frame[name] = values[:, j]
        return frame.sort_values("run_order", kind="stable").reset_index(drop=True)

    def __len__(self) -> int:
        return self.n_runs

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Design):
            return NotImplemented
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            same = np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b
            if not same:
                return False
        return True

    __hash__ = None  # mutable-looking arrays inside: not hashable

    def __str__(self) -> str:
        return "\n".join(self.summary_lines())

    def summary_lines(self) -> list[str]:
        """Readable facts about the design, one per line (used by the CLI)."""
        lines = [f"kind: {self.kind}", f"runs: {self.n_runs} in {self.n_blocks} block(s)"]
        lines.append("factors: " + ", ".join(
            f"{f.name} [{f.low:g}, {f.high:g}]{' ' + f.unit if f.unit else ''}"
            for f in self.factors
        ))
        if self.alpha is not None:
            name = self.info.get("alpha_name", "")
            lines.append(f"alpha: {self.alpha:.6g}" + (f" ({name})" if name else ""))
        if self.info.get("face"):
            lines.append(f"face: {self.info['face']}")
        if self.generators:
            lines.append(f"generators: {self.generators} (resolution {self.resolution})")
            lines.append("aliases (main effects and two-factor interactions):")
            lines.extend(f"  {chain}" for chain in self.aliases)
        if self.center_points:
            lines.append("centre points per block: " + ", ".join(map(str, self.center_points)))
        labels = {"criterion": "criterion", "model_size": "model parameters",
                  "d_efficiency": "D-efficiency %", "i_efficiency": "I-efficiency %",
                  "augmented_runs": "augmented runs"}
        for key, label in labels.items():
            if key in self.info:
                value = self.info[key]
                lines.append(f"{label}: {value:.4g}" if isinstance(value, float)
                             else f"{label}: {value}")
        drawn = (f" (drawn at random; --seed {self.seed} repeats this design)"
                 if self.info.get("seed_drawn") else "")
        if self.kind == "optimal":
            # the seed drives the exchange's random starts whether or not runs are shuffled
            lines.append(f"seed: {self.seed}{drawn}")
            lines.append("run order: randomised within blocks" if self.info.get("randomized")
                         else "run order: standard order")
        else:
            lines.append(f"run order: randomised within blocks, seed {self.seed}{drawn}"
                         if self.seed is not None else "run order: standard order")
        return lines

    def to_dict(self) -> dict:
        """JSON-able form of everything in the design (the ``.design.json`` content)."""
        return {
            "format": FORMAT,
            "version": self.version,
            "kind": self.kind,
            "factors": [f.to_dict() for f in self.factors],
            "alpha": self.alpha,
            "generators": self.generators,
            "resolution": self.resolution,
            "center_points": list(self.center_points),
            "seed": self.seed,
            "info": self.info,
            "coded": self.coded.tolist(),
            "block": self.block.tolist(),
            "run_order": self.run_order.tolist(),
        }

    @classmethod
    def from_dict(cls, d: dict) -> Design:
        if d.get("format") != FORMAT:
            raise RsmError(f"not a design file: format is {d.get('format')!r}, expected {FORMAT!r}")
        try:
            return cls(
                factors=tuple(Factor.from_dict(f) for f in d["factors"]),
                coded=np.array(d["coded"], dtype=float).reshape(-1, len(d["factors"])),
                block=d["block"],
                run_order=d["run_order"],
                kind=d["kind"],
                alpha=d.get("alpha"),
                generators=d.get("generators"),
                resolution=d.get("resolution"),
                center_points=tuple(d.get("center_points", ())),
                seed=d.get("seed"),
                info=d.get("info", {}),
                version=d.get("version", ""),
            )
        except KeyError as exc:
            raise RsmError(f"design file lacks the key {exc.args[0]!r}") from exc

    def save(self, path: str | os.PathLike, force: bool = False) -> tuple[Path, Path]:
        """Write the run sheet ``path`` (CSV) and ``<stem>.design.json`` beside it.

        Refuses to replace either file unless ``force``; the two are written together,
        all or nothing (:func:`rsm.fileio.write_files_atomic`).
        Returns the two paths.
        """
        csv_path, json_path = sheet_paths(path)
        write_files_atomic({csv_path: self.to_frame().to_csv(index=False),
                            json_path: json.dumps(self.to_dict(), indent=1) + "\n"}, force=force)
        return csv_path, json_path

    @classmethod
    def load(cls, path: str | os.PathLike) -> Design:
        """Read a design saved by :meth:`save` (give the CSV or the ``.design.json`` path).

        The JSON is the record; the run sheet beside it must still agree with it
        (same rows, same settings), so an edited sheet is caught, not trusted.
        Every error names the file it is about.
        """
        csv_path, json_path = sheet_paths(path)
        if not json_path.exists():
            raise RsmError(f"{json_path} not found; a design is saved as a CSV plus this file")
        try:
            d = json.loads(read_input_text(json_path, "design file"))  # no FIFO, no device
        except json.JSONDecodeError as exc:
            raise RsmError(
                f"{json_path}: not valid JSON (line {exc.lineno}, column {exc.colno})"
            ) from exc
        except RecursionError:
            raise RsmError(f"{json_path}: nested too deeply to be a design file") from None
        if not isinstance(d, dict):
            raise RsmError(
                f"{json_path}: a design file holds a JSON object, got {type(d).__name__}"
            )
        try:
            design = cls.from_dict(d)
        except RsmError as exc:
            raise RsmError(f"{json_path}: {exc}") from exc
        except (TypeError, ValueError, AttributeError) as exc:
            raise RsmError(
                f"{json_path}: malformed design file ({exc}); save the design again"
            ) from exc
        if csv_path.exists():
            _check_sheet(design, csv_path)
        return design


def sheet_paths(path: str | os.PathLike) -> tuple[Path, Path]:
    """``runs.csv`` or ``runs.design.json`` -> (``runs.csv``, ``runs.design.json``)."""
    p = Path(path)
    if p.name.endswith(".design.json"):
        stem = p.name[: -len(".design.json")]
        return p.with_name(stem + ".csv"), p
    return p, p.with_name(p.stem + ".design.json")


def _check_sheet(design: Design, csv_path: Path) -> None:
    try:
        with open_input(csv_path, "run sheet") as fh:
            sheet = pd.read_csv(fh)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RsmError(
            f"{csv_path}: cannot read the run sheet ({exc}); save the design again"
        ) from exc
    expected = design.to_frame()
    refuse_duplicates(csv_columns(csv_path), str(csv_path))
    missing = [c for c in expected.columns if c not in sheet.columns]
    if missing:
        raise RsmError(f"{csv_path}: columns {missing} are missing; restore the run sheet")
    if len(sheet) != len(expected):
        raise RsmError(
            f"{csv_path}: {len(sheet)} rows but the design has {len(expected)}; "
            "regenerate the run sheet with Design.save(..., force=True)"
        )
    # Rows are matched by std_order, so a sheet re-sorted in a spreadsheet still loads.
    if sorted(sheet["std_order"].tolist()) != list(range(1, len(expected) + 1)):
        raise RsmError(f"{csv_path}: std_order must hold 1..{len(expected)} once each")
    by_std = expected.set_index("std_order")
    for col in expected.columns[1:]:
        a = pd.to_numeric(sheet[col], errors="coerce").to_numpy(dtype=float)
        b = by_std.loc[sheet["std_order"], col].to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isclose(a, b, rtol=1e-9, atol=1e-12))
        if bad.size:
            row = int(bad[0])
            raise RsmError(
                f"{csv_path}: line {row + 2} (std_order {sheet['std_order'].iloc[row]}), "
                f"column {col!r} is {str(sheet[col].iloc[row])!r} but the design says "
                f"{b[row]:.10g}; the run sheet was edited — save the design again"
            )


def build(
    factors: Sequence[Factor],
    coded: np.ndarray,
    block: Sequence[int] | None,
    kind: str,
    randomize: bool,
    seed: int | None,
    **meta: object,
) -> Design:
    """Assemble a :class:`Design` from standard-order points and randomise within blocks."""
    coded = np.asarray(coded, dtype=float)
    n = coded.shape[0]
    block = np.ones(n, dtype=int) if block is None else np.asarray(block, dtype=int)
    seed, drawn = drawn_seed(seed) if randomize else (check_seed(seed), False)
    run_order = randomized_run_order(block, seed if randomize else None)
    if drawn:
        meta["info"] = {**dict(meta.get("info") or {}), "seed_drawn": True}
    return Design(
        factors=tuple(factors), coded=coded, block=block, run_order=run_order, kind=kind,
        seed=seed if randomize else None, **meta,
    )


def drawn_seed(seed: int | None) -> tuple[int, bool]:
    """``seed`` checked, or a fresh one when None — recorded and printed so even an unseeded
    design can be reproduced — and whether it was drawn.

    >>> drawn_seed(7)
    (7, False)
    """
    seed = check_seed(seed)
    if seed is not None:
        return seed, False
    return int(np.random.SeedSequence().entropy % (2**32)), True


def randomized_run_order(block: np.ndarray, seed: int | None) -> np.ndarray:
    """Run numbers for standard-order rows: blocks run in order, runs shuffled inside each.

    ``seed=None`` keeps the standard order.

    >>> randomized_run_order(np.array([1, 1, 2, 2]), None).tolist()
    [1, 2, 3, 4]
    >>> sorted(randomized_run_order(np.array([1, 1, 2, 2]), 7)[2:].tolist())
    [3, 4]
    """
    rng = np.random.default_rng(seed) if seed is not None else None
    run_order = np.empty(block.size, dtype=int)
    start = 1
    for b in np.unique(block):
        rows = np.flatnonzero(block == b)
        order = rng.permutation(rows) if rng is not None else rows
        run_order[order] = np.arange(start, start + rows.size)
        start += rows.size
    return run_order


def yates_sorted(points: np.ndarray) -> np.ndarray:
    """Rows of a factorial building block in Yates order (first factor changes fastest).

    >>> yates_sorted(np.array([[1, 1], [-1, 1], [1, -1], [-1, -1]])).tolist()
    [[-1, -1], [1, -1], [-1, 1], [1, 1]]
    """
    points = np.asarray(points)
    return points[np.lexsort(points.T)]


def check_count(value: object, name: str, minimum: int = 0) -> int:
    """A non-negative whole number of runs (centre points, replicates, run count)."""
    return whole_number(value, name, minimum)


#: Rough bytes per run and factor of a design under construction (Python tuples of
#: floats from itertools.product, the coded and actual arrays, the run-sheet frame).
BYTES_PER_VALUE = 64


def check_design_size(n_runs: float, n_columns: int, what: str) -> None:
    """Refuse a design of ``n_runs`` rows by ``n_columns`` before building it (:mod:`rsm.limits`).

    >>> check_design_size(2.0**30, 30, "a two-level factorial of 30 factors")
    Traceback (most recent call last):
    ...
    rsm.errors.RsmError: a two-level factorial of 30 factors (1.07e+09 runs) would need about ...
    """
    check_size(f"{what} ({n_runs:.3g} runs)", float(n_runs) * max(n_columns, 1) * BYTES_PER_VALUE)


def check_seed(seed: object) -> int | None:
    """A randomisation seed: None (a fresh one is drawn) or a whole number >= 0.

    >>> check_seed(-5)
    Traceback (most recent call last):
    ...
    rsm.errors.RsmError: seed must be at least 0, got -5
    """
    return seed_number(seed)


def coded_within(factors: Sequence[Factor], frame: pd.DataFrame, what: str) -> np.ndarray:
    """Factor columns of a frame in actual units -> coded (n, k), naming missing columns."""
    missing = [f.name for f in factors if f.name not in frame.columns]
    if missing:
        raise RsmError(f"{what} lacks the factor columns {missing}")
    values = frame[[f.name for f in factors]].to_numpy(dtype=float)
    if not np.all(np.isfinite(values)):
        raise RsmError(f"{what} holds missing or non-numeric factor values")
    return to_coded(factors, values)
