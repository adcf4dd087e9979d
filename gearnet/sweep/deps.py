"""The sweep's optional dependencies (the `sweep` extra): a clear message when one is missing."""
from __future__ import annotations

import importlib.util

PACKAGES = {"distributed": "dask[distributed]", "pandas": "pandas", "pyarrow": "pyarrow"}


class MissingDependency(ImportError):
    """A package of the `sweep` extra is not installed (the command line exits with code 2)."""


def require(*modules) -> None:
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        names = ", ".join(PACKAGES.get(m, m) for m in missing)
        raise MissingDependency(f"sweeps need {names}, not installed: pip install 'gearnet[sweep]'")
