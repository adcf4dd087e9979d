"""Shared fixtures and helpers, and the test tiers.

Every test belongs to one tier, the folder it is in, and carries that tier's marker, so that each
tier runs alone (`python -m pytest -m unit`):

- unit: one component, formula or input/output module against a hand calculation;
- equivalence: the compiled kernel against the reference oracle (tests/oracle/reference.py),
  integrators against each other, structural properties of the assembled matrices;
- literature: the model against published values (Lin & Parker, Harris, IEC 61400-1, Ren et
  al.), each with its source and the tolerance the source supports;
- e2e: end to end (the command line, recordings, the real viewer, notebooks, the report).

A test in one folder that checks what another tier checks says so with that tier's marker.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest
import yaml

import gearnet

ROOT = Path(__file__).resolve().parents[1]
# The derived-data cache (gearnet.disk_cache) of this test run: not the user's, gone afterwards.
_CACHE = tempfile.TemporaryDirectory(prefix="gearnet-test-cache-")
os.environ.setdefault("GEARNET_CACHE_DIR", _CACHE.name)
TIERS = ("unit", "equivalence", "literature", "e2e")
LIN_PARKER_YAML = ROOT / "assemblies" / "lin_parker_1999.yaml"
MODELS = Path(__file__).resolve().parent / "models"
SEED_YAML = MODELS / "seed_kinematics.yaml"


def spinning_planet(w=100.0, k=1e6, m=1.0) -> dict:
    """A planet (x, y only) on an isotropic bearing k to a carrier driven at w rad/s (the input
    body): in the carrier frame m (q'' + 2 W J q' - W^2 q) + k q = 0, so with z = x + i y,
    (lambda + W)^2 = k/m: frequencies sqrt(k/m) - W and sqrt(k/m) + W (the centripetal -m W^2 makes
    the split exact). The stage block needs a sun, a ring and meshes: heavy, stiffly supported,
    the meshes 1e-3 N/m (1e-9 of k); the carrier inertia 1e6 kg m^2 adds r_c^2 m / J_c = 1e-8 to
    the planet's tangential compliance. These move the two frequencies by about 1e-8 relative."""
    stiff = {"x": "1e14 N/m", "y": "1e14 N/m"}
    heavy = {"mass": 1e3, "inertia": 1e3, "pressure_angle": "20 deg"}
    return {
        "options": {"gravity": False, "dofs": ["x", "y", "theta"]},
        "speed": {"body": "s.carrier", "value": f"{w} rad/s"},
        "stages": {"s": {
            "planets": 1,
            "sun": {**heavy, "base_radius": "40 mm"},
            "ring": {**heavy, "base_radius": "150 mm"},
            "planet": {"mass": m, "inertia": 1e-3, "base_radius": "50 mm", "pressure_angle": "20 deg",
                       "dofs": ["x", "y"]},
            "carrier": {"mass": 1e3, "inertia": 1e6, "radius": "100 mm"},
            "sun_mesh": {"stiffness": "1e-3 N/m", "damping": 0},
            "ring_mesh": {"stiffness": "1e-3 N/m", "damping": 0},
            "planet_bearing": {"stiffness": {"x": k, "y": k}},
            "sun_support": {"stiffness": stiff},
            "carrier_support": {"stiffness": stiff},
            "ring_support": {"stiffness": {**stiff, "theta": "1e14 N*m/rad"}},
        }},
    }


def run_cli(capsys, *argv):
    """(exit code, stdout, stderr) of `gearnet ARGV` in this process."""
    from gearnet.cli import main
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def info_is_located_error(capsys, path, *fragments) -> list:
    """`gearnet info path`: exit 2, every line located in `path`, no traceback, the first line naming
    each of `fragments`; its lines."""
    code, out, err = run_cli(capsys, "info", path)
    lines = err.strip().splitlines()
    assert code == 2, (out, err)
    assert lines and all(line.startswith(f"{path}:") for line in lines) and "Traceback" not in err, lines
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines


def swept_table(tmp_path_factory, sweep) -> Path:
    """The table of a bundled sweep run on a local cluster of two workers (the e2e tests' fixture)."""
    from gearnet.cli import main
    out = tmp_path_factory.mktemp(Path(sweep).stem) / "table.parquet"
    assert main(["sweep", str(sweep), "--workers", "2", "-o", str(out), "--quiet"]) == 0
    return out


def read_png(path, min_size=(300, 600), coloured=True):
    """A figure's PNG read back (matplotlib.image.imread) as floats (h, w, channels), asserted to be
    a picture: at least min_size pixels (h, w), not nearly uniform, over 1 % of it drawn, some colour
    (with `coloured`)."""
    import matplotlib.image
    img = matplotlib.image.imread(str(path))
    assert img.ndim == 3 and img.shape[2] in (3, 4), img.shape
    assert img.shape[0] >= min_size[0] and img.shape[1] >= min_size[1], img.shape
    rgb = img[..., :3]
    assert rgb.std() > 0.02, f"{path}: nearly uniform"
    assert (rgb.min(axis=2) < 0.9).mean() > 0.01, f"{path}: under 1 % of the pixels drawn"
    assert not coloured or ((rgb.max(axis=2) - rgb.min(axis=2)) > 0.2).mean() > 0.001, f"{path}: no coloured pixels"
    return img


def svg_text(path) -> str:
    """The text of a figure's SVG, which must parse as XML with an <svg> root."""
    import xml.etree.ElementTree as ET
    root = ET.parse(path).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg", root.tag
    return " ".join(t.strip() for t in root.itertext() if t.strip())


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


def pytest_collection_modifyitems(config, items):
    """The folder's tier marker on each test that carries none of its own."""
    for item in items:
        if any(item.get_closest_marker(t) for t in TIERS):
            continue
        folder = Path(str(item.fspath)).parent.name
        if folder in TIERS:
            item.add_marker(getattr(pytest.mark, folder))
