"""Package discovery plus the mapping of the top-level ``datasets/`` folder.

``datasets/`` must not be importable under its own name (it would shadow the
``datasets`` library), so it is shipped as the resource package
``rsm._datasets``; all other metadata is in pyproject.toml.
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["rsm", "rsm.*", "drillstring", "drillstring.*"])
    + ["rsm._datasets"],
    package_dir={"rsm._datasets": "datasets"},
)
