"""Checks of a results file read back (gearnet.reader, gearnet.sinks.zarr_read): what a damaged or
foreign .npz or .zarr holds is refused with gearnet.errors.ResultsFileError, one line naming the
file and what is wrong, never read as results (no NaN times, no string for a flag).
"""
from __future__ import annotations

import json
import math

import numpy as np

from ..errors import GearnetError, ResultsFileError, quoted
from ..files import shown

NUMERIC = "fiu"  # dtype kinds of sample arrays: float, int, unsigned


def bad(path, what: str, cause: BaseException | None = None) -> ResultsFileError:
    """ResultsFileError "<path>: <what>[ (<cause, shortened>)]"."""
    detail = ""
    if cause is not None:
        text = " ".join(str(cause).split()) or type(cause).__name__
        detail = f" ({type(cause).__name__}: {text[:120]})"
    return ResultsFileError(f"{shown(path)}: {what}{detail}")


def json_object(path, key: str, text, default=None) -> dict:
    """The JSON object of metadata `key` (a JSON string in the file); `default` when absent."""
    if text is None or (isinstance(text, str) and text == ""):
        if default is None:
            raise bad(path, f"metadata {key!r} is missing")
        return dict(default)
    if not isinstance(text, str):
        raise bad(path, f"metadata {key!r} is {type(text).__name__}, not a JSON string")
    try:
        value = json.loads(text)
    except ValueError as exc:
        raise bad(path, f"metadata {key!r} is not JSON", exc) from None
    if not isinstance(value, dict):
        raise bad(path, f"metadata {key!r} is {type(value).__name__}, not a JSON object")
    return value


def model_info(path, text):
    """The ModelInfo of metadata `info`/`model_info` (None when absent or empty)."""
    if text is None or text == "":
        return None
    from .model_info import ModelInfo
    data = json_object(path, "info", text)
    try:
        info = ModelInfo.from_dict(data)
    except GearnetError:
        raise
    except Exception as exc:  # noqa: BLE001 - any field missing or of the wrong type
        raise bad(path, "metadata 'info' is not a gearnet model description", exc) from None
    if not (isinstance(info.name, str) and isinstance(info.file, str)
            and all(isinstance(d.name, str) and isinstance(d.unit, str) for d in info.dofs)):
        raise bad(path, "metadata 'info': a name, file or DOF that is not a string")
    hz = [*info.natural_frequencies, *info.characteristic_frequencies.values()]
    if not all(math.isfinite(f) and f >= 0 for f in hz):
        raise bad(path, "metadata 'info': a frequency that is negative, NaN or infinite")
    return info


def flag(path, key: str, value) -> bool:
    """A true/false metadata value, refused when it is anything else (the string "false")."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise bad(path, f"metadata {key!r} is {quoted(value)}, not true or false")


def text(path, key: str, value) -> str:
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind == "U":
        value = str(value)
    if not isinstance(value, str):
        raise bad(path, f"metadata {key!r} is {type(value).__name__}, not a string")
    return value


def names(path, key: str, value) -> list:
    """A 1-D array (or list) of strings: DOF, mesh or connector DOF names."""
    if isinstance(value, np.ndarray):
        if value.ndim != 1 or (value.size and value.dtype.kind != "U"):
            raise bad(path, f"{key!r} is not a list of names (dtype {value.dtype}, shape {value.shape})")
        return [str(s) for s in value]
    if not isinstance(value, (list, tuple)) or not all(isinstance(s, str) for s in value):
        raise bad(path, f"{key!r} is not a list of names")
    return list(value)


def samples(path, key: str, a, shape: tuple) -> np.ndarray:
    """A numeric sample array of exactly `shape` (None entries: any length)."""
    a = np.asarray(a)
    if a.dtype.kind not in NUMERIC:
        raise bad(path, f"{key!r} holds {a.dtype} values, not numbers")
    if a.ndim != len(shape) or any(want is not None and got != want for got, want in zip(a.shape, shape)):
        raise bad(path, f"{key!r} has shape {a.shape}, expected {tuple('n' if w is None else w for w in shape)}")
    return a


def times(path, t) -> np.ndarray:
    """The time samples: numbers, 1-D, finite and non-decreasing."""
    t = samples(path, "time", t, (None,))
    if t.size and not np.all(np.isfinite(t)):
        raise bad(path, f"'time' holds {int(np.sum(~np.isfinite(t)))} NaN or infinite values")
    if t.size > 1 and np.any(np.diff(t) < 0):
        raise bad(path, "'time' goes backwards")
    return t
