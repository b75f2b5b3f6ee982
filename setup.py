"""Build step: copy the source tree's shaders and assets into the package of a wheel.

Everything else is in pyproject.toml. The folders to copy are listed once, in
``pv112demo/resources.py`` (``RESOURCES``), which this file loads on its own (the package's
dependencies need not be installed to build it). An editable install copies nothing: it runs
from the source tree, where ``pv112demo.resources`` finds the folders themselves.
"""

import importlib.util
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def _resources() -> dict:
    # Loaded as a file, not imported: pv112demo/__init__ and its dependencies are not needed.
    spec = importlib.util.spec_from_file_location("_pv112demo_resources",
                                                  HERE / "pv112demo" / "resources.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.RESOURCES


class BuildPyWithResources(build_py):
    """build_py, plus the resource folders that live outside the package."""

    def run(self) -> None:  # noqa: D102
        super().run()
        if getattr(self, "editable_mode", False):
            return
        for source, packaged in _resources().values():
            if source.startswith("pv112demo/"):
                continue  # package data already (pyproject's package-data)
            target = Path(self.build_lib) / "pv112demo" / packaged
            if target.exists():
                shutil.rmtree(target)
            shutil.copytree(HERE / source, target,
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


setup(cmdclass={"build_py": BuildPyWithResources})
