"""Shared fixtures and helpers for the component and assembly tests."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

import gearnet

ROOT = Path(__file__).resolve().parents[1]
LIN_PARKER_YAML = ROOT / "assemblies" / "lin_parker_1999.yaml"
MODELS = Path(__file__).resolve().parent / "models"
SEED_YAML = MODELS / "seed_kinematics.yaml"


def read_yaml(path) -> dict:
    """A model file as plain Python data, to edit and pass to gearnet.load(dict)."""
    with open(path) as f:
        return yaml.safe_load(f)


def write_yaml(tmp_path, name: str, text: str) -> Path:
    path = Path(tmp_path) / name
    path.write_text(text)
    return path


def lin_parker_turning(rpm=1000.0) -> dict:
    """Lin & Parker's stage with the carrier driven (ring held by its torsional support), gravity
    on, and damping everywhere, so that every rotating-frame term is non-zero."""
    doc = read_yaml(LIN_PARKER_YAML)
    doc["options"]["gravity"] = True
    doc["speed"] = {"body": "stage1.carrier", "value": f"{rpm} rpm"}
    stage = doc["stages"]["stage1"]
    stage["sun_mesh"]["damping"] = "300 N*s/m"
    stage["ring_mesh"]["damping"] = "450 N*s/m"
    stage["planet_bearing"]["damping"] = {"x": "500 N*s/m", "y": "800 N*s/m"}
    stage["carrier_support"]["damping"] = {"x": "2000 N*s/m", "y": "2000 N*s/m", "theta": "3 N*m*s/rad"}
    stage["sun_support"]["damping"] = {"x": "1000 N*s/m", "y": "1000 N*s/m"}
    stage["ring_support"]["damping"] = {"x": "1500 N*s/m", "y": "1500 N*s/m", "theta": "20 N*m*s/rad"}
    return doc


@pytest.fixture(scope="session")
def lin_parker():
    """Lin & Parker (1999) example stage, 3 planets, carrier at rest (assemblies/lin_parker_1999.yaml)."""
    return gearnet.load(LIN_PARKER_YAML)


@pytest.fixture(scope="session")
def lin_parker_modes(lin_parker):
    return lin_parker.modes()


@pytest.fixture(scope="session")
def seed_at_rest():
    """The seed gearbox of tests/models/seed_kinematics.yaml without its input speed."""
    doc = read_yaml(SEED_YAML)
    doc.pop("speed")
    return gearnet.load(doc)
