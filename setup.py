"""Package discovery plus shipping of the top-level ``datasets/`` folder.

``datasets/`` must not be importable under its own name (it would shadow the
``datasets`` library), so a wheel carries a copy at ``rsm/_datasets``;
:mod:`rsm.datasets` reads that copy, or the source tree's ``datasets/`` in an
editable install. All other metadata is in pyproject.toml.
"""

import shutil
from pathlib import Path

from setuptools import find_packages, setup
from setuptools.command.build_py import build_py


class BuildPyWithDatasets(build_py):
    def run(self):
        super().run()
        source = Path(__file__).resolve().parent / "datasets"
        target = Path(self.build_lib) / "rsm" / "_datasets"
        shutil.copytree(source, target, dirs_exist_ok=True)


setup(
    packages=find_packages(include=["rsm", "rsm.*", "drillstring", "drillstring.*"]),
    cmdclass={"build_py": BuildPyWithDatasets},
)
