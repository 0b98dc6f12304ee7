"""Canonical JSON: the one text every drillrsm hash is taken of, and the JSON file layout.

Sorted keys, and NaN/infinity refused (they are not JSON and would not round-trip),
so equal data give equal text whatever the dict order. Two separator styles exist
because hashes already shipped depend on them: a model's identity
(:meth:`rsm.model.ResponseModel.data_hash`, printed in generated code and FMUs)
hashes json's default ``", "``/``": "`` form (``compact=False``); a sweep store's
configuration key hashes the compact form. Changing either would change every
published hash, so both stay, here.

Examples
--------
>>> canonical_json({"b": 1, "a": [1.5, None]})
'{"a":[1.5,null],"b":1}'
>>> canonical_json({"b": 1, "a": 2}, compact=False)
'{"a": 2, "b": 1}'
>>> sha256_hex(canonical_json({"a": 1}))[:12]
'015abd7f5cc5'
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from typing import Any


def canonical_json(data: Any, *, compact: bool = True,
                   default: Callable[[Any], Any] | None = None) -> str:
    """Sorted-key JSON of ``data``; ``ValueError`` on NaN/inf, ``TypeError`` on other types.

    ``default`` turns an object json cannot write into one it can (e.g. its ``to_dict()``).
    """
    return json.dumps(data, sort_keys=True, allow_nan=False, default=default,
                      separators=(",", ":") if compact else None)


def sha256_hex(text: str) -> str:
    """SHA-256 hex digest of ``text`` encoded as UTF-8."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def json_file_text(data: Any) -> str:
    """The text of a drillrsm JSON file (a model file): indented, key order kept, NaN refused.

    >>> print(json_file_text({"b": 1}), end="")
    {
      "b": 1
    }
    """
    return json.dumps(data, indent=2, allow_nan=False) + "\n"
