"""Fuzzing `gearnet.open` and the outputs (issue 15, item 11), with the rule of tests/e2e/test_fuzz.py:
every case ends with results or a one-line error that says where, no traceback, within 10 s and
500 MB, and no wrong numbers.

gearnet.open: a real run's .npz and .zarr (a store of several chunks), damaged (cut short, a byte
flipped, a member or chunk deleted or cut, a declared shape made huge, an array of strings or of
the wrong shape, NaN times, metadata of the wrong type, `complete: "false"`), read with channel
patterns drawn among good, padded, empty, integer and 100,000-character ones. A case either gives
Results whose every number is the run's (a prefix of its samples; a channel not read all NaN;
time finite and non-decreasing; meta["complete"] true or false), or raises a GearnetError of one
line, at most 400 characters, naming the file (or, for a pattern, the pattern).

Outputs: a run written by every sink to a target drawn among good and unwritable ones (a missing
folder, a path through a file, a folder where a file goes, a name too long, /proc): the file
appears whole (read back equal where gearnet.open reads it) and nothing else beside it, or an
OutputError of one line naming the path, and what was at the target is untouched.

The number of gearnet.open cases is GEARNET_FUZZ_CASES (150 by default; CI sets 500), the outputs
a tenth of it (a recording takes a second); derandomized, no example database.
"""
from __future__ import annotations

import json
import resource
import shutil
import tempfile
import zipfile
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
pytest.importorskip("zarr")
from fuzz_rules import fuzz_cases, fuzz_settings, pick_from, time_bound  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import gearnet  # noqa: E402
from gearnet.errors import GearnetError, OutputError  # noqa: E402
from gearnet.output.sink import write_all  # noqa: E402
from gearnet.sinks import SUFFIXES, write_results  # noqa: E402
from gearnet.sinks.zarr import ZarrSink  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "assemblies" / "helical_pair.yaml"
CASES = fuzz_cases(150)
TIME_LIMIT = 10  # s of CPU per case
MEMORY_LIMIT = 500 * 2**20  # bytes per case
MESSAGE_MAX = 400
PATTERNS = [None, "*", ["*", "!*.velocity"], "time ", "  mesh34.force", ["! *.velocity"], "", " ", "!", 5, [5],
            ["*.force", None], "x" * 100_000, "nothing.here", "*.dte", ["gear3.x", "bearing3.Fx"], b"time", 3.5]
ATTRIBUTES = {"complete": ["false", 1, None, "true", [], 0.0], "status": [5, None, ["ok"]],
              "meta": [5, "[]", "{", '"x"', "null", '{"complete": "false"}'],
              "layout": ["[]", "{}", '{"dof_names": 5}', "5", 7], "channels": ["[1]", '["nothing"]', "{}", 3, "[]"],
              "model_info": ["{}", "[", '{"name": 5}', 5]}
STORE_CHANNELS = ["time", "gear3.x", "gear3.theta", "gear4.x.velocity", "mesh34.force", "mesh34.dte", "bearing3.Fx",
                  "loads.input"]
NPZ_META = ['{"complete": "false"}', '{"complete": 0}', "[1, 2]", '"text"', "{", "null"]


@pytest.fixture(scope="module")
def run():
    """A real run of 1,001 samples, every channel."""
    return gearnet.load(MODEL).simulate(0.01, dt=1e-5, output_dt=1e-5, method="rk4")


@pytest.fixture(scope="module")
def originals(run, tmp_path_factory):
    folder = tmp_path_factory.mktemp("originals")
    write_results(run, folder / "run.npz")
    # A store of a few channels, of every kind (fewer files to copy per case), in chunks of 256 samples.
    kept = replace(run, meta={**run.meta, "channels": STORE_CHANNELS})
    write_all(ZarrSink(folder / "run.zarr", block_bytes=8 * 256 * len(STORE_CHANNELS)), kept)
    assert len(list((folder / "run.zarr" / "time" / "c").iterdir())) >= 3
    return folder


def _rss() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def bounded(call):
    """call() within TIME_LIMIT s of CPU (fuzz_rules.time_bound); (its value or the exception, peak
    bytes over the start)."""
    start = _rss()
    with time_bound(TimeoutError, cpu=TIME_LIMIT):
        try:
            out = call()
        except Exception as exc:  # noqa: BLE001 - judged by the caller
            out = exc
    return out, _rss() - start


# --- damage ---------------------------------------------------------------------------------------

def damage_npz(path: Path, op: str, draw) -> None:
    data = bytearray(path.read_bytes())
    if op == "cut":
        path.write_bytes(bytes(data[:draw(len(data))]))
    elif op == "flip":
        i = draw(len(data))
        data[i] ^= 1 << draw(8)
        path.write_bytes(bytes(data))
    else:
        with zipfile.ZipFile(path) as z:
            members = {n: z.read(n) for n in z.namelist()}
        names = sorted(members)
        name = names[draw(len(names))]
        if op == "drop":
            del members[name]
        elif op == "huge":  # the header declares far more than the member holds
            members[name] = _huge(members[name])
        elif op == "strings":
            members[name] = _npy(np.array(["a", "b"]))
        elif op == "shape":
            members[name] = _npy(np.zeros((3, 2)))
        elif op == "nan_time":
            members["time.npy"] = _npy(np.full(1001, np.nan))
        elif op == "meta":
            members["meta.npy"] = _npy(np.array(NPZ_META[draw(len(NPZ_META))]))
        elif op == "info":
            members["info.npy"] = _npy(np.array(['{"name": 5}', "[]", "{"][draw(3)]))
        elif op == "status":
            members["status.npy"] = _npy(np.array([1, 2]))
        with zipfile.ZipFile(path, "w") as z:
            for n, b in members.items():
                z.writestr(n, b)


def _huge(member: bytes) -> bytes:
    """The .npy member with its shape's first length made 10**13, its data as they were."""
    import io

    from numpy.lib import format as npy
    f = io.BytesIO(member)
    version = npy.read_magic(f)
    shape, fortran, dtype = (npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0)(f)
    out = io.BytesIO()
    npy.write_array_header_2_0(out, {"descr": npy.dtype_to_descr(dtype), "fortran_order": fortran,
                                     "shape": (10 ** 13, *shape[1:])})
    return out.getvalue() + member[f.tell():]


def _npy(a) -> bytes:
    import io
    buf = io.BytesIO()
    np.save(buf, a, allow_pickle=False)
    return buf.getvalue()


def damage_zarr(path: Path, op: str, draw) -> None:
    arrays = sorted(p for p in path.iterdir() if p.is_dir())
    array = arrays[draw(len(arrays))]
    chunks = sorted((array / "c").iterdir()) if (array / "c").is_dir() else []
    if op in ("drop_chunk", "cut_chunk", "flip_chunk") and chunks:
        chunk = chunks[draw(len(chunks))]
        data = bytearray(chunk.read_bytes())
        if op == "drop_chunk":
            chunk.unlink()
        elif op == "cut_chunk":
            chunk.write_bytes(bytes(data[:draw(len(data))]))
        else:
            i = draw(len(data))
            data[i] ^= 1 << draw(8)
            chunk.write_bytes(bytes(data))
    elif op == "drop_array":
        shutil.rmtree(array)
    elif op in ("attribute", "huge", "dtype", "root_cut", "root_flip"):
        root = path / "zarr.json"
        text = root.read_text()
        if op == "root_cut":
            root.write_text(text[:draw(len(text))])
            return
        if op == "root_flip":
            data = bytearray(text.encode())
            data[draw(len(data))] ^= 1 << draw(7)
            root.write_bytes(bytes(data))
            return
        doc = json.loads(text)
        if op == "attribute":
            key = sorted(ATTRIBUTES)[draw(len(ATTRIBUTES))]
            doc["attributes"][key] = ATTRIBUTES[key][draw(len(ATTRIBUTES[key]))]
        else:
            entry = doc["consolidated_metadata"]["metadata"][array.name]
            if op == "huge":
                entry["shape"] = [10 ** 15]
            else:
                entry["data_type"] = ["int32", "bool", "float32", "string"][draw(4)]
            own = json.loads((array / "zarr.json").read_text())
            own.update(shape=entry["shape"], data_type=entry["data_type"])
            (array / "zarr.json").write_text(json.dumps(own))
        root.write_text(json.dumps(doc))
    elif op == "nan_time":
        import zarr
        zarr.open_array(path / "time", mode="r+")[5] = np.nan


NPZ_OPS = ["cut", "flip", "drop", "huge", "strings", "shape", "nan_time", "meta", "info", "status", "none"]
ZARR_OPS = ["drop_chunk", "cut_chunk", "flip_chunk", "drop_array", "attribute", "huge", "dtype", "root_cut",
            "root_flip", "nan_time", "none"]


# --- the judgement ----------------------------------------------------------------------------------

def agrees(back, run) -> None:
    """Every number of `back` is the run's: a prefix of its samples, a channel not read all NaN."""
    n = len(back.time)
    assert n <= len(run.time) and np.array_equal(back.time, run.time[:n]), "times that are not the run's"
    assert np.all(np.isfinite(back.time)) and np.all(np.diff(back.time) >= 0)
    assert isinstance(back.meta.get("complete"), bool), back.meta.get("complete")

    def same(got, want, what):
        got = np.asarray(got, dtype=float)
        assert np.all(np.isnan(got)) or np.array_equal(got, want[:n], equal_nan=True), f"{what}: other numbers"

    for j, d in enumerate(back.dof_names):
        same(back.q[:, j], run.q[:, run.dof_names.index(d)], d)
        if back.v is not None:
            same(back.v[:, j], run.v[:, run.dof_names.index(d)], f"{d}.velocity")
    for j, m in enumerate(back.mesh_names):
        same(back.mesh_force[:, j], run.mesh_force[:, run.mesh_names.index(m)], f"{m}.force")
        same(back.mesh_dte[:, j], run.mesh_dte[:, run.mesh_names.index(m)], f"{m}.dte")
    for k, f in back.support_force.items():
        for j in range(f.shape[1]):
            same(f[:, j], run.support_force[k][:, j], k)
    for k, c in back.channels.items():
        same(c, run.channels[k], k)


def judged_error(exc, path) -> None:
    assert isinstance(exc, GearnetError), f"{type(exc).__name__}: {str(exc)[:300]}"
    text = str(exc)
    assert "\n" not in text and 0 < len(text) <= MESSAGE_MAX, f"a message of {len(text)} characters: {text[:200]!r}"
    assert str(path) in text or "channel pattern" in text or text.startswith("no channel"), f"not located: {text!r}"


@fuzz_settings(CASES)
@given(kind=st.sampled_from([".npz", ".zarr"]), data=st.data())
def test_a_damaged_results_file_is_refused_in_one_line_never_read_wrong(run, originals, kind, data):
    op = data.draw(st.sampled_from(NPZ_OPS if kind == ".npz" else ZARR_OPS), label="damage")
    patterns = data.draw(st.sampled_from(PATTERNS), label="channels")
    draw = pick_from(data)
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-open-") as tmp:
        path = Path(tmp) / f"run{kind}"
        if kind == ".npz":
            shutil.copy(originals / "run.npz", path)
            if op != "none":
                damage_npz(path, op, draw)
        else:
            shutil.copytree(originals / "run.zarr", path)
            if op != "none":
                damage_zarr(path, op, draw)
        out, peak = bounded(lambda: gearnet.open(path, channels=patterns))
        if isinstance(out, BaseException):
            judged_error(out, path)
        else:
            agrees(out, run)
    assert peak < MEMORY_LIMIT, f"{peak / 1e6:.0f} MB in one case"


# --- outputs ----------------------------------------------------------------------------------------

TARGETS = ["good", "older", "missing_folder", "through_a_file", "folder", "long_name", "proc"]


@fuzz_settings(max(20, CASES // 10))
@given(suffix=st.sampled_from(SUFFIXES), target=st.sampled_from(TARGETS))
def test_an_output_is_written_whole_or_refused_in_one_line(run, suffix, target):
    small = run.samples(0, 50)
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-out-") as tmp:
        tmp = Path(tmp)
        (tmp / "a_file").write_text("x")
        path = {"missing_folder": tmp / "no" / f"x{suffix}", "through_a_file": tmp / "a_file" / f"x{suffix}",
                "long_name": tmp / ("n" * 300 + suffix), "proc": Path("/proc") / f"x{suffix}"}.get(target,
                                                                                               tmp / f"x{suffix}")
        if target == "folder":
            path.mkdir()
            (path / "mine.txt").write_text("mine")
        if target == "older":
            path.write_bytes(b"older")
        before = sorted(p.name for p in tmp.iterdir())
        out, peak = bounded(lambda: write_results(small, path))
        if isinstance(out, BaseException):
            assert isinstance(out, OutputError), f"{type(out).__name__}: {str(out)[:300]}"
            text = str(out)
            assert "\n" not in text and len(text) <= MESSAGE_MAX and "Errno" not in text, text
            assert str(path)[:60] in text, f"not located: {text!r}"
            assert sorted(p.name for p in tmp.iterdir()) == before  # nothing left, nothing removed
            if target == "older":
                assert path.read_bytes() == b"older"
            if target == "folder":
                assert (path / "mine.txt").read_text() == "mine"
        else:
            assert target in ("good", "older"), f"{target} written"
            assert sorted(p.name for p in tmp.iterdir()) == sorted({*before, path.name})  # no temporary left
            if suffix in (".npz", ".zarr"):
                agrees(gearnet.open(path), small)
    assert peak < MEMORY_LIMIT, f"{peak / 1e6:.0f} MB in one case"
