"""Atomic file writing shared by every stage: never a half-written file, never
an overwrite of something a user made unless they asked for it (``force``)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from rsm.errors import RsmError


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
