"""gearnet.run_settings: the one registry of integrator methods and the one resolver of a run's
settings (issue 15, items 6 and 11), from every source: the defaults, the assembly's `run:` and
`outputs:` sections, keyword arguments (Model), command-line options, a sweep case."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

import gearnet
from gearnet.errors import SpecError, SpecErrors
from gearnet.run_settings import (
    DEFAULT_METHOD,
    DEFAULT_RTOL,
    DEFAULTS,
    MAX_STEPS,
    METHODS,
    RANGES,
    RunSettingsError,
    resolve_run_settings,
)

ROOT = Path(__file__).resolve().parents[2]
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
WHERE = {k: ("a.yaml", 7, f"run.{k}") for k in ("t_end", "dt", "output_dt", "method", "rtol", "atol")}


def file_where(run):
    return {k: WHERE[k] for k in run}


# --- the registry ---------------------------------------------------------------------------------

def test_registry_entries_are_complete():
    from gearnet.analysis.simulate import LOOPS
    assert DEFAULT_METHOD == "dopri5" and DEFAULT_METHOD in METHODS
    for name, m in METHODS.items():
        assert m.name == name and m.summary and callable(LOOPS[m.loop])  # its driver (gearnet.analysis.simulate)
        assert m.takes_dt is (not m.adaptive)
        assert (m.default_rtol is None) is (not m.adaptive)  # rk4 takes no rtol; every adaptive one has one
    assert METHODS["dopri5"].default_rtol == METHODS["tsit5"].default_rtol == DEFAULT_RTOL == 1e-5


def test_every_surface_offers_the_registry():
    """The YAML's run.method, the sweep's run.method and --method list the registry, and the
    compiled loop's default rtol is the registry's (there were 1e-5 and 1e-6)."""
    import inspect

    from gearnet.analysis.simulate import DopriBlocks
    from gearnet.assembly.parse import RUN_PARAMS
    from gearnet.cli import build_parser
    from gearnet.sweep.spec import RUN as SWEEP_RUN
    assert RUN_PARAMS["method"].choices == SWEEP_RUN["method"].choices == tuple(METHODS)
    run_parser = build_parser()._subparsers._group_actions[0].choices["run"]
    method = next(a for a in run_parser._actions if a.dest == "method")
    assert list(method.choices) == list(METHODS)
    assert inspect.signature(DopriBlocks).parameters["rtol"].default == DEFAULT_RTOL


# --- the resolver: sources and precedence ---------------------------------------------------------

def test_defaults():
    s = resolve_run_settings()
    assert (s.t_end, s.dt, s.output_dt, s.method, s.rtol, s.atol) == (1.0, None, 1e-4, "dopri5", 1e-5, None)
    assert set(s.sources.values()) == {"default"}


def test_file_then_overrides():
    run = {"t_end": 0.5, "method": "rk4", "dt": 2e-5, "output_dt": 2e-4}
    s = resolve_run_settings(run, file_where=file_where(run))
    assert (s.t_end, s.dt, s.output_dt, s.method) == (0.5, 2e-5, 2e-4, "rk4")
    assert s.sources["dt"] == "a.yaml:7: run.dt" and s.sources["rtol"] == "default"
    s = resolve_run_settings(run, {"dt": 1e-5, "t_end": 0.1}, file_where=file_where(run), labels={"dt": "--dt"})
    assert (s.t_end, s.dt, s.output_dt) == (0.1, 1e-5, 2e-4)
    assert (s.sources["dt"] == "--dt" and s.sources["t_end"] == "t_end="
            and s.sources["output_dt"] == "a.yaml:7: run.output_dt")


def test_scipy_defaults_and_rk4_default_interval():
    s = resolve_run_settings(None, {"method": "Radau"})
    assert (s.rtol, s.atol, s.dt) == (1e-8, 1e-12, None)
    # rk4's default interval is 1e-4 s in whole steps: never a conflict of the defaults with a dt
    assert resolve_run_settings(None, {"method": "rk4", "dt": 3e-5}).output_dt == pytest.approx(9e-5)
    assert resolve_run_settings(None, {"method": "rk4", "dt": 1e-3}).output_dt == pytest.approx(1e-3)
    assert resolve_run_settings(None, {"method": "rk4"}).dt == DEFAULTS["dt"]


def test_as_dict_of_rk4_keeps_the_sweep_hash_keys():
    """A sweep case's hash covers its run dict: rk4's is what it was (t_end, dt, output_dt, method)."""
    s = resolve_run_settings({"method": "rk4"})
    assert s.as_dict() == {"t_end": 1.0, "dt": 1e-5, "output_dt": 1e-4, "method": "rk4"}
    assert set(resolve_run_settings().as_dict()) == {"t_end", "dt", "output_dt", "method", "rtol", "atol"}


# --- dt with an adaptive method: refused, or (given below the method) noted, never ignored ----------

def test_dt_with_the_default_method_is_refused():
    with pytest.raises(RunSettingsError, match=r"^--dt: dopri5 \(the default method\) chooses its own steps and "
                                               r"takes no dt: set its accuracy with --rtol/--atol, or a fixed "
                                               r"step with --method rk4$"):
        resolve_run_settings(None, {"dt": 1e-5}, labels={"dt": "--dt", "rtol": "--rtol", "atol": "--atol",
                                                         "method": "--method"})
    with pytest.raises(SpecError) as info:
        resolve_run_settings({"dt": 1e-5}, file_where=WHERE)
    assert (info.value.file, info.value.line, info.value.key) == ("a.yaml", 7, "run.dt")
    with pytest.raises(RunSettingsError,
                       match=r'^dt=: tsit5 chooses its own steps .* rtol=/atol=, or a fixed step with method="rk4"$'):
        resolve_run_settings(None, {"dt": 1e-5, "method": "tsit5"})


def test_a_file_dt_under_an_adaptive_option_is_noted():
    run = {"method": "rk4", "dt": 1e-5}
    s = resolve_run_settings(run, {"method": "dopri5"}, file_where=file_where(run), labels={"method": "--method"})
    assert s.dt is None and s.method == "dopri5"
    assert s.notes == ("a.yaml:7: run.dt (1e-05) not used: --method dopri5 chooses its own steps",)


def test_rtol_and_atol_with_rk4():
    with pytest.raises(RunSettingsError,
                       match=r'^rtol=: rk4 takes a fixed step dt, not rtol: give dt, or choose method="dopri5"$'):
        resolve_run_settings(None, {"method": "rk4", "rtol": 1e-6})
    with pytest.raises(SpecError, match="takes a fixed step dt, not atol: give dt, or choose run.method: dopri5"):
        resolve_run_settings({"method": "rk4", "atol": 1e-9}, file_where=WHERE)
    s = resolve_run_settings({"rtol": 1e-6}, {"method": "rk4"}, file_where=WHERE)
    assert s.rtol is None and "not used" in s.notes[0]


# --- physical ranges and the run's size -------------------------------------------------------------

@pytest.mark.parametrize("key, value", [
    ("rtol", 0.5), ("rtol", 1e-13), ("rtol", 0.0), ("atol", 2.0), ("atol", 0.0), ("atol", 1e-320), ("atol", -1e-9),
    ("dt", 1e300), ("dt", 1.0), ("dt", 1e-12), ("t_end", 0.0), ("t_end", math.inf), ("t_end", math.nan),
    ("t_end", 1e6), ("output_dt", 1e3), ("output_dt", -1.0), ("rtol", True), ("dt", "1e-5"),
])
def test_out_of_range_is_refused(key, value):
    method = "rk4" if key == "dt" else "dopri5"
    with pytest.raises(RunSettingsError, match=rf"^{key}=: "):
        resolve_run_settings(None, {key: value, "method": method})


def test_ranges_hold_their_bounds():
    for key, (lo, hi, _) in RANGES.items():
        method = "rk4" if key == "dt" else "dopri5"
        extra = {"t_end": 1e5} if key == "output_dt" else {"output_dt": 1.0} if key == "t_end" else {}
        resolve_run_settings(None, {key: hi, "method": method, **extra})
        if lo > 0:
            resolve_run_settings(None, {key: lo, "method": method,
                                        **({"t_end": 1e-3} if key in ("dt", "output_dt") else {})})


def test_a_run_writes_at_least_two_samples():
    with pytest.raises(RunSettingsError, match="a run writes at least 2 samples"):
        resolve_run_settings(None, {"method": "rk4", "t_end": 1e-4, "output_dt": 1e-3})
    with pytest.raises(RunSettingsError, match="a run writes at least 2 samples"):
        resolve_run_settings(None, {"t_end": 5e-5})  # the default output_dt, 1e-4 s
    assert resolve_run_settings(None, {"t_end": 1e-4}).t_end == 1e-4


def test_step_and_sample_limits_before_any_work():
    with pytest.raises(RunSettingsError, match=r"^dt=: t_end / dt = 1e\+13 steps, over the limit of 1e\+12"):
        resolve_run_settings(None, {"method": "rk4", "t_end": 1e4, "dt": 1e-9})
    with pytest.raises(RunSettingsError, match=r"samples, over the limit of 1e\+12"):
        resolve_run_settings(None, {"t_end": 1e4, "output_dt": 1e-9})
    assert MAX_STEPS == 1e12
    with pytest.raises(RunSettingsError, match="must be a multiple of dt"):
        resolve_run_settings(None, {"method": "rk4", "dt": 1e-5, "output_dt": 1.5e-5})


def test_cross_check_blames_the_setting_given_last():
    run = {"method": "rk4", "output_dt": 1e-4}
    with pytest.raises(RunSettingsError, match=r"^--dt: output_dt"):
        resolve_run_settings(run, {"dt": 3e-5}, file_where=file_where(run), labels={"dt": "--dt"})


def test_a_sweep_case_is_located_in_the_sweep_file():
    where = {"dt": ("s.yaml", 4, "case 2 (x): run.dt")}
    with pytest.raises(SpecError) as info:
        resolve_run_settings(None, {"dt": 1e-5}, override_where=where)
    assert str(info.value).startswith("s.yaml:4: case 2 (x): run.dt: dopri5 (the default method)")


# --- the assembly's sections and Model ---------------------------------------------------------------

def assembly(tmp_path, extra):
    path = tmp_path / "a.yaml"
    path.write_text(HELICAL.read_text() + extra)
    return path


def test_yaml_run_method_is_read(tmp_path):
    """run: {method: rk4} was refused for every method ("could not convert string to float")."""
    model = gearnet.load(assembly(tmp_path, "run: {method: rk4, dt: 2e-5 s}\n"))
    s = model.run_settings()
    assert (s.method, s.dt) == ("rk4", 2e-5)
    assert s.sources["method"].endswith(": run.method")
    from gearnet.output.model_info import ModelInfo
    assert ModelInfo.from_model(model).run["method"] == "rk4"


@pytest.mark.parametrize("extra, key, fragment", [
    ("run: {dt: 1e-5 s}\n", "run.dt", "dopri5 (the default method) chooses its own steps"),
    ("run: {rtol: 0.5}\n", "run.rtol", "above the limit of 0.01"),
    ("run: {atol: 2 m}\n", "run.atol", "above the limit of 1e-07 m"),
    ("run: {atol: 0}\n", "run.atol", "must be positive"),
    ("run: {dt: 1e6 s, method: rk4}\n", "run.dt", "above the limit of 0.1 s"),
    ("run: {t_end: 1 ms, method: rk4, output_dt: 2 ms}\n", "run.t_end", "at least 2 samples"),
    ("outputs: {interval: 2 s}\n", "outputs.interval", "at least 2 samples"),  # against the default t_end, 1 s
    ("run: {method: rk4, rtol: 1e-6}\n", "run.rtol", "takes a fixed step dt, not rtol"),
])
def test_yaml_run_block_is_checked_when_read(tmp_path, extra, key, fragment):
    path = assembly(tmp_path, extra)
    with pytest.raises(SpecErrors) as info:
        gearnet.load(path)
    (error,) = info.value.errors
    assert (error.file, error.key) == (str(path), key) and fragment in error.message, str(error)
    assert error.line == len(HELICAL.read_text().splitlines()) + 1


def test_model_resolves_kwargs_over_the_file(tmp_path):
    model = gearnet.load(assembly(tmp_path, "run: {t_end: 0.2 s, method: rk4, dt: 2e-5 s}\n"))
    s = model.run_settings(dt=1e-5)
    assert (s.t_end, s.dt, s.method) == (0.2, 1e-5, "rk4") and s.sources["dt"] == "dt="
    with pytest.raises(RunSettingsError, match=r"^rtol=: rk4"):
        model.run_settings(rtol=1e-6)
    s = model.run_settings(method="dopri5")
    assert s.dt is None and s.rtol == DEFAULT_RTOL and s.notes


def test_model_simulate_defaults_to_dopri5():
    """Model.simulate used rk4 while `gearnet run` used dopri5: one default now."""
    model = gearnet.load(HELICAL)
    r = model.simulate(2e-3, output_dt=1e-4)
    assert r.meta["method"] == "dopri5" and r.meta["rtol"] == DEFAULT_RTOL and r.meta["dt"] is None
    assert len(r.time) == 21
    with pytest.raises(RunSettingsError, match=r"^dt=: dopri5 \(the default method\)"):
        model.simulate(2e-3, dt=1e-5)
