"""The installed package version (``rsm.__version__``), importable without ``rsm.fit``.

>>> isinstance(__version__, str)
True
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("drillrsm")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
