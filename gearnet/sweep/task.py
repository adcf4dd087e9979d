"""One case on a worker: load the model with the case's overrides, simulate, reduce to the table's
row, write the case's store when asked. `run_case` never raises: a problem becomes the row's
status (`failed`, with the error) and a run that stops early is `diverged` (with the reason).

Each worker process loads (or, once, compiles) the numba kernels before its first case, so that a
case's wall time and real-time factor measure the integration alone; the kernels' cache on disk is
shared by every process (gearnet/kernel/__pycache__).
"""
from __future__ import annotations

import math
import os
import socket
import time
import traceback
from datetime import datetime, timezone

from ..version import __version__

_WARM = {}  # the warm-up runs done in this process, by method
STATUSES = ("ok", "diverged", "failed")


def run_case(payload: dict) -> dict:
    started = time.perf_counter()
    row = case_row(payload)
    try:
        _simulate(payload, row)
    except Exception as exc:  # noqa: BLE001 - the row says why; the other cases go on
        failed(row, exc)
    row["total_time"] = time.perf_counter() - started
    row["finished"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    return row


def case_row(payload: dict) -> dict:
    """A case's row before it runs: failed until it has run."""
    return {"case": payload["index"], "label": payload["label"], "hash": payload["hash"], "status": "failed",
            "error": "", "worker": f"{socket.gethostname()}:{os.getpid()}", "gearnet_version": __version__,
            **{k: payload["run"][k] for k in ("t_end", "dt", "output_dt", "method")}}


def failed(row: dict, exc: BaseException) -> None:
    """The row of a case that raised (inside an except clause: the traceback is the current one)."""
    row["status"] = "failed"
    row["error"] = _one_line(exc)
    row["traceback"] = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))[-4000:]


def _simulate(p: dict, row: dict) -> None:
    """The case's run streamed into its statistics (and its store): memory one block of samples."""
    from ..run_settings import resolve_run_settings
    case = prepare_case(p, row)
    t, cpu = time.perf_counter(), time.process_time()
    settings = resolve_run_settings(None, p["run"])
    summary = case.model.stream(p["run"]["t_end"], case.sinks, channels=None, settings=settings, info=case.info)
    finish_case(case, summary, row, time.perf_counter() - t, time.process_time() - cpu)


class PreparedCase:
    """A case's model and the sinks its run streams into: its statistics, design loads and store;
    its ModelInfo (made once: a modal analysis), for its run too."""

    def __init__(self, model, sinks, design, store, info):
        self.model, self.sinks, self.design, self.store, self.info = model, sinks, design, store, info


def prepare_case(p: dict, row: dict) -> PreparedCase:
    """Load the case's model (and the kernels, once per process) and make its sinks; the row gets
    load_time, warmup_time and skip."""
    from ..analysis.case_loads import design_load_sinks
    from ..analysis.window import startup_skip
    from ..output.model_info import ModelInfo
    from .channels import WindowStats
    t = time.perf_counter()
    model = load_case_model(p)
    row["load_time"] = time.perf_counter() - t
    row["warmup_time"] = _warm(model, p["run"]["method"])
    skip, _ = startup_skip(p["skip"], 0.0, p["run"]["t_end"])
    row["skip"] = skip
    info = ModelInfo.from_model(model)
    design = design_load_sinks(info, skip, p.get("exponents"))  # fatigue, bearing life
    sinks = [WindowStats(skip, p["channels"]), *design]
    store = _store_sink(p.get("store"), row, model, p["channels"])
    if store is not None:
        sinks.append(store)
    return PreparedCase(model, sinks, design, store, info)


def finish_case(case: PreparedCase, summary, row: dict, wall: float, cpu: float) -> None:
    """The row of a case's run (its RunSummary): timings, statistics, design loads, status."""
    from ..analysis.case_loads import row_columns
    from ..analysis.gear_inputs import rating_columns
    row.update(wall_time=wall, cpu_time=cpu, simulated_time=summary.simulated,
               rtf=summary.simulated / wall if wall > 0 else float("nan"))
    if case.store is not None:
        row["store"], row["store_error"] = case.store.outcome()
    if summary.status == "ok":
        columns, units, n, unmatched = summary.closed[0]
        row.update(columns)
        loads, loads_units = row_columns(*summary.closed[1:1 + len(case.design)])
        gears, gears_units = rating_columns(case.model)  # what gearnet life rates the gears with (ISO 6336)
        loads_units = {**loads_units, **gears_units}
        row.update(loads)
        row.update(gears)
        row["samples"] = n
        row["_units"] = {**units, **loads_units}
        row["_unmatched"] = unmatched
        row["status"] = "ok"
        bad = next((k for k, v in loads.items() if _fatigue_column(k) and not math.isfinite(v)), None)
        if bad is not None:  # a row marked ok carries numbers the lifetime can combine
            row["status"], row["error"] = "failed", f"design load {bad} is {loads[bad]!r}: not a finite number"
    else:
        row["status"] = "diverged"
        row["error"] = summary.status


def load_case_model(p: dict):
    """The case's model: the base file's text (as hashed) read with the case's overrides."""
    from ..assembly.parse import load_spec
    from ..input.overrides import Override
    from ..input.yamlio import parse_yaml
    from ..model import Model
    errors: list = []
    overrides = [Override(k, v, f, line, prefix) for k, v, f, line, prefix in p["overrides"]]
    spec = load_spec(parse_yaml(p["base_text"], p["base_file"]), file=p["base_file"], errors=errors,
                     overrides=overrides)
    model = Model(spec, errors)
    if errors:
        from ..errors import SpecErrors
        raise SpecErrors(errors)
    return model


def _warm(model, method=None) -> float:
    """Load (or compile) the loop that runs `method` (None: every loop) once per process, as
    gearnet run does (run_settings.warm_up_runs); the seconds it took (0 when already done)."""
    from ..run_settings import resolve_run_settings, warm_up_runs
    todo = {name: given for name, given in warm_up_runs(method).items() if name not in _WARM}
    t = time.perf_counter()
    for name, given in todo.items():
        model.simulate(settings=resolve_run_settings(None, {**given, "method": name}))
        _WARM[name] = True
    return time.perf_counter() - t if todo else 0.0


def zarr_sink_missing() -> str:
    """'' when the .zarr sink is there; else why the stores are skipped."""
    try:
        from ..sinks import sink_class
        sink_class(".zarr")
    except ValueError:
        return "no .zarr sink in this gearnet (gearnet.sinks): the case's store was not written"
    except ImportError as exc:
        return f"the .zarr sink cannot be imported ({exc}): the case's store was not written"
    return ""


def _store_sink(path, row, model, channels):
    """The case's store of the channels matching `channels` as a sink that never stops the run
    (StoreSink), or None (no store asked for; no .zarr sink: the reason in the row), in the case's
    outputs.precision (its assembly's, or the sweep's `set`). The selection is made only for a store
    (matching the patterns takes a good part of a second on a large model)."""
    if not path:
        return None
    missing = zarr_sink_missing()
    if missing:
        row["store"], row["store_error"] = "", missing
        return None
    from ..output.selection import SelectedSink
    from ..sinks import sink_for
    precision = model.spec.outputs.get("precision") or "float64"
    return StoreSink(SelectedSink(sink_for(path, precision=precision),
                                  model.output_selection(model.output_names(channels))))


class StoreSink:
    """A case's .zarr store: a failure to write it is the row's store_error, not the case's: the
    statistics are still good. Forwards the sink contract to `inner` until it fails."""

    def __init__(self, inner):
        self.inner, self.path, self.error, self.written = inner, inner.path, "", None

    def _guard(self, call, *args):
        if self.error:
            return None
        try:
            return call(*args)
        except Exception as exc:  # noqa: BLE001 - the row says why
            self.error = f"store not written: {_one_line(exc)}"
            self.inner.abort()
            return None

    def open(self, info, meta):
        self._guard(self.inner.open, info, meta)

    def write(self, chunk):
        self._guard(self.inner.write, chunk)

    def close(self, status):
        self.written = self._guard(self.inner.close, status)
        return self.written

    def abort(self):
        self.inner.abort()

    def outcome(self) -> tuple:
        """(path written, '') or ('', why not)."""
        return (str(self.written), "") if self.written is not None and not self.error else ("", self.error)


def _fatigue_column(column) -> bool:
    """The window, its N_ref and the DELs: every ok row has them finite."""
    from ..analysis.case_loads import N_REF, WINDOW
    return column in (WINDOW, N_REF) or ".DEL_m" in column


def _one_line(exc) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__
