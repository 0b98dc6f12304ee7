"""Atomic file writing shared by every stage: never a half-written file, never
an overwrite of something a user made unless they asked for it (``force``)."""

from __future__ import annotations

import io
import os
import tempfile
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
    p = Path(path)
    if p.exists() and not force:
        raise RsmError(f"{p} exists; pass force=True (CLI: --force) to overwrite it")
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        # mkstemp creates 0600; give the file the mode a plain open() would have.
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def figure_png(fig: Figure, dpi: int = 110, tight: bool = False) -> bytes:
    """A matplotlib figure rendered to PNG bytes (for embedding or writing)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight" if tight else None)
    return buf.getvalue()


def write_figure(fig: Figure, path: str | os.PathLike, force: bool = False, dpi: int = 110,
                 tight: bool = False) -> Path:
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
