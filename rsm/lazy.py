"""Lazy package attributes shared by ``rsm`` and ``drillstring``.

A package lists names that live in heavier modules; they are imported on first
access and then bound in the package namespace, so later lookups are plain
attribute reads.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_getattr(package: str, namespace: dict[str, Any], attributes: Mapping[str, str],
                 submodules: Sequence[str]) -> Callable[[str], Any]:
    """A module-level ``__getattr__`` for ``package``.

    ``attributes`` maps a name to the module defining it; ``submodules`` are
    imported as ``package.name``.

    >>> ns = {}
    >>> get = lazy_getattr("rsm", ns, {"Factor": "rsm.factors"}, ["terms"])
    >>> get("Factor").__name__, "Factor" in ns, get("terms").__name__
    ('Factor', True, 'rsm.terms')
    """

    def __getattr__(name: str) -> Any:
        if name in attributes:
            value = getattr(importlib.import_module(attributes[name]), name)
        elif name in submodules:
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    return __getattr__
