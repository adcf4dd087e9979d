"""The parts library, the assemblies and the sweeps that ship with gearnet.

They live at the top of the repository (library/, assemblies/, sweeps/) and are installed inside
the package as gearnet.library, gearnet.assemblies and gearnet.sweeps (setup.py). An installed or
editable gearnet finds them through the import system; a source checkout run without installing,
beside the package.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

_SOURCE = Path(__file__).resolve().parents[2]


def _data_dir(name: str) -> Path:
    try:
        spec = importlib.util.find_spec(f"gearnet.{name}")
    except ImportError:
        spec = None
    if spec is not None and spec.submodule_search_locations:
        return Path(list(spec.submodule_search_locations)[0])
    return _SOURCE / name


LIBRARY_DIR = _data_dir("library")
ASSEMBLY_DIR = _data_dir("assemblies")
SWEEP_DIR = _data_dir("sweeps")


def bundled_assemblies() -> dict:
    """{name: path} of the bundled assemblies (`ren2015_wind_turbine`, ...)."""
    return {p.stem: p for p in sorted(ASSEMBLY_DIR.glob("*.yaml"))}


def resolve_assembly(path) -> str:
    """`path` itself when it exists or names a folder; else the bundled assembly of that name
    (with or without `.yaml`), so that `gearnet run ren2015_wind_turbine` works from anywhere."""
    p = Path(path)
    if p.exists() or len(p.parts) != 1:
        return str(path)
    found = bundled_assemblies().get(p.stem if p.suffix in (".yaml", ".yml") else p.name)
    return str(found) if found is not None else str(path)


def resolve_sweep(path) -> str:
    """`path` itself when it exists or names a folder; else the bundled sweep of that name
    (`gearnet sweep ren2015_smoke`)."""
    p = Path(path)
    if p.exists() or len(p.parts) != 1:
        return str(path)
    found = SWEEP_DIR / (p.name if p.suffix in (".yaml", ".yml") else f"{p.name}.yaml")
    return str(found) if found.is_file() else str(path)
