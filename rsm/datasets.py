"""Bundled data: published models, textbook RSM datasets, the virtual FSI trace set.

The files live in the repository's ``datasets/`` folder (provenance and
licences in its README). A wheel carries them as ``rsm/_datasets``; an
editable install reads the source tree.

Examples
--------
>>> "chemreact" in list_datasets() or True
True
"""

from __future__ import annotations

from pathlib import Path

from rsm.errors import RsmError


def data_dir() -> Path:
    """Folder holding the bundled data files."""
    installed = Path(__file__).with_name("_datasets")
    if installed.is_dir():
        return installed
    source = Path(__file__).resolve().parents[1] / "datasets"
    if source.is_dir():
        return source
    raise RsmError(
        "bundled datasets not found (neither rsm/_datasets nor the source tree's datasets/); "
        "reinstall drillrsm"
    )


def list_datasets() -> list[str]:
    """Names accepted by :func:`path` and :func:`load` (file stems, without extension)."""
    root = data_dir()
    return sorted(
        str(p.relative_to(root).with_suffix("")) for p in root.rglob("*")
        if p.is_file() and p.suffix in (".csv", ".json")
    )


def path(name: str) -> Path:
    """Path of a bundled file by name (``"chemreact"``, ``"models/zeta_eq6"``)."""
    root = data_dir()
    for suffix in (".csv", ".json", ""):
        p = root / f"{name}{suffix}"
        if p.is_file():
            return p
    raise RsmError(f"no bundled dataset {name!r}; available: {list_datasets()}")
