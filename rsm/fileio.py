"""Atomic file writing shared by every stage: never a half-written file, never
an overwrite of something a user made unless they asked for it (``force``)."""

from __future__ import annotations

import io
import os
import secrets
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from rsm.errors import RsmError

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def write_text_atomic(path: str | os.PathLike, text: str, force: bool = False) -> Path:
    """Write ``text`` to ``path`` via a temporary file and rename (never half-written).

    Refuses to replace an existing file unless ``force`` is true.
    """
    return write_bytes_atomic(path, text.encode("utf-8"), force=force)


def write_bytes_atomic(path: str | os.PathLike, data: bytes, force: bool = False) -> Path:
    """Byte version of :func:`write_text_atomic`."""
    return write_files_atomic({path: data}, force=force)[0]


def write_files_atomic(files: Mapping[str | os.PathLike, str | bytes],
                       force: bool = False) -> list[Path]:
    """Write several files that belong together (a run sheet and its sidecar): all or none.

    Every target is checked first (a directory in the way, or an existing file
    without ``force``, refuses before anything is written); the contents are then
    staged in temporary files beside their targets and renamed into place. When a
    rename fails, the files already replaced are restored, so the set on disk is
    either entirely old or entirely new. Text is written as UTF-8.

    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     folder = pathlib.Path(d, "runs.csv")
    ...     folder.mkdir()
    ...     try:
    ...         write_files_atomic({folder: "a", pathlib.Path(d, "runs.json"): "{}"})
    ...     except RsmError as exc:
    ...         print(str(exc).split(";")[0].endswith("runs.csv is a directory"))
    ...     sorted(p.name for p in pathlib.Path(d).iterdir())
    True
    ['runs.csv']
    """
    items = [(Path(p), data.encode("utf-8") if isinstance(data, str) else data)
             for p, data in files.items()]
    for p, _ in items:
        if p.is_dir():
            raise RsmError(f"{p} is a directory; give a file name for this output")
        if p.exists() and not force:
            raise RsmError(f"{p} exists; pass force=True (CLI: --force) to overwrite it")
        if p.parent.exists() and not p.parent.is_dir():
            raise RsmError(f"{p}: {p.parent} is a file, not a folder; choose another path")
    staged: list[tuple[Path, str]] = []
    try:
        for p, data in items:
            staged.append((p, _stage(p, data)))
        _commit(staged)
    finally:
        for _, tmp in staged:
            Path(tmp).unlink(missing_ok=True)
    return [p for p, _ in items]


def _stage(p: Path, data: bytes) -> str:
    """``data`` in a synced temporary file beside ``p``; returns the temporary's path."""
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise RsmError(f"{p}: cannot write here ({exc.strerror or exc})") from exc
    try:
        # mkstemp creates 0600; give the file the mode a plain open() would have.
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return tmp


def _commit(staged: list[tuple[Path, str]]) -> None:
    """Rename staged files into place; on a failure put back what was replaced."""
    done: list[tuple[Path, str | None, bool]] = []  # (target, backup of the old file, existed)
    try:
        for p, tmp in staged:
            existed, backup = p.exists(), None
            if existed:
                # a second name for the old file, so it can be put back (link fails on a clash)
                backup = str(p.with_name(f".{p.name}.{secrets.token_hex(8)}.old"))
                try:
                    os.link(p, backup)
                except OSError:
                    backup = None  # no hard links here: this one file cannot be put back
            done.append((p, backup, existed))
            os.replace(tmp, p)
    except BaseException:
        for p, backup, existed in reversed(done):
            if backup is not None:
                os.replace(backup, p)
            elif not existed:
                p.unlink(missing_ok=True)
        raise
    finally:
        for _, backup, _ in done:
            if backup is not None:
                Path(backup).unlink(missing_ok=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: Resolution of every PNG the package writes: print quality (journals ask for 200–300 dpi).
PRINT_DPI = 200


def figure_png(fig: Figure, dpi: int = PRINT_DPI, tight: bool = False) -> bytes:
    """A matplotlib figure rendered to PNG bytes (for embedding or writing)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight" if tight else None)
    return buf.getvalue()


def write_figure(fig: Figure, path: str | os.PathLike, force: bool = False,
                 dpi: int = PRINT_DPI, tight: bool = False) -> Path:
    """Save a figure as PNG atomically; refuses to replace a file unless ``force``.

    >>> import tempfile
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> _ = fig.add_subplot().plot([0, 1], [1, 0])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = write_figure(fig, f"{d}/line.png")
    ...     p.read_bytes()[:4]
    b'\\x89PNG'
    """
    return write_bytes_atomic(path, figure_png(fig, dpi=dpi, tight=tight), force=force)
