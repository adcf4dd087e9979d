"""The sweep file, a case's resolved inputs and hash, the statistics and one case run on its own
(without Dask): the pieces of `gearnet sweep` that do not need a cluster."""
import math
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from gearnet.errors import SpecErrors
from gearnet.output.channels import select
from gearnet.sweep.case import resolve_cases, value_columns
from gearnet.sweep.channels import RunningStats
from gearnet.sweep.spec import load_sweep
from gearnet.sweep.task import run_case

ROOT = Path(__file__).resolve().parents[2]


def sweep_file(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


BASIC = """\
    base: helical_pair
    set: {run.t_end: 2 ms}
    grid:
      speed.value: [1000 rpm, 1500 rpm]
      connectors.mesh34.damping_ratio: [0.02, 0.05, 0.1]
    cases:
      - {label: stiff, connectors.mesh34.damping_ratio: 0.2, run: {dt: 2e-5 s, output_dt: 4e-5 s}}
    run: {dt: 1e-5 s, output_dt: 1e-4 s, method: rk4}
    analysis: {skip: 0.5 ms}
"""


def test_grid_and_cases(tmp_path):
    spec = load_sweep(sweep_file(tmp_path, BASIC))
    assert len(spec.cases) == 7
    assert [c.label for c in spec.cases[:3]] == [  # the last key fastest
        "value=1000 rpm, damping_ratio=0.02", "value=1000 rpm, damping_ratio=0.05", "value=1000 rpm, damping_ratio=0.1"]
    last = spec.cases[-1]
    assert last.label == "stiff"
    assert last.run["dt"] == pytest.approx(2e-5) and last.run["output_dt"] == pytest.approx(4e-5)
    assert [o.key for o in last.overrides] == ["run.t_end", "connectors.mesh34.damping_ratio"]  # set, then its own
    assert spec.varied == ["speed.value", "connectors.mesh34.damping_ratio"]
    cases = resolve_cases(spec)
    assert cases[0].run == {"t_end": pytest.approx(2e-3), "dt": pytest.approx(1e-5), "output_dt": pytest.approx(1e-4),
                            "method": "rk4"}  # t_end from the assembly's run section after `set`
    assert cases[0].skip == pytest.approx(5e-4)
    values = value_columns(cases, spec.varied)
    per_case, unit = values["speed.value"]
    assert unit == "rad/s" and per_case[0] == pytest.approx(1000 * 2 * np.pi / 60) and per_case[6] is None
    assert values["connectors.mesh34.damping_ratio"][0][6] == 0.2


def test_hash_keys_on_the_inputs_not_the_path(tmp_path):
    a = resolve_cases(load_sweep(sweep_file(tmp_path, BASIC)))
    other = tmp_path / "elsewhere"
    other.mkdir()
    b = resolve_cases(load_sweep(sweep_file(other, BASIC, "renamed.yaml")))
    assert [c.hash for c in a] == [c.hash for c in b]
    assert len({c.hash for c in a}) == 7
    c = resolve_cases(load_sweep(sweep_file(tmp_path, BASIC.replace("2 ms", "3 ms"), "t.yaml")))
    assert not {x.hash for x in a} & {x.hash for x in c}  # a run setting is an input of every case


def test_errors_are_located_in_the_sweep_file(tmp_path):
    path = sweep_file(tmp_path, """\
        base: helical_pair
        grd: {}
        grid:
          connectors.mesh34.damping_ratoi: [0.1]
          speed.value: [1000 rpm, 2 kg]
        cases:
          - {conectors.mesh.damping_ratio: 0.2}
        run: {t_end: -1 s, method: euler}
        outputs: {channels: gear1.theta}
    """)
    with pytest.raises(SpecErrors) as exc:
        resolve_cases(load_sweep(path))
    lines = str(exc.value).splitlines()
    f = str(path)
    assert f"{f}:2: grd: unknown key (did you mean 'grid'?); a sweep has name, description, base, set, grid, cases, " \
           f"run, outputs, analysis, batch" in lines
    assert f"{f}:8: run.t_end: must be positive" in lines
    assert any(line.startswith(f"{f}:8: run.method: euler is not one of dopri5, tsit5, rk4") for line in lines)
    assert any(line.startswith(f"{f}:9: outputs.channels: expected a list of name patterns") for line in lines)
    assert len(lines) == 4  # the sweep's own problems first; the cases are read when those are fixed
    path.write_text(path.read_text().replace("grd: {}\n", "").replace("t_end: -1 s, method: euler", "t_end: 1 ms")
                    .replace("channels: gear1.theta", "channels: [gear1.theta]"))
    with pytest.raises(SpecErrors) as exc:
        resolve_cases(load_sweep(path))
    lines = str(exc.value).splitlines()
    assert f"{f}:3: grid.connectors.mesh34.damping_ratoi: unknown key (did you mean 'damping_ratio'?)" in lines
    assert f"{f}:4: grid.speed.value: '2 kg' is a mass, expected angular_velocity (rpm, rad/s)" in lines
    assert any(line.startswith(f"{f}:6: cases[0].conectors: unknown top-level key (did you mean 'connectors'?)")
               for line in lines)


def test_base_not_found_and_duplicate_cases(tmp_path):
    with pytest.raises(SpecErrors) as exc:
        load_sweep(sweep_file(tmp_path, "base: helical_pear\n"))
    assert "file not found: helical_pear" in str(exc.value) and "did you mean 'helical_pair'" in str(exc.value)
    with pytest.raises(SpecErrors) as exc:
        resolve_cases(load_sweep(sweep_file(tmp_path, """\
            base: helical_pair
            grid: {connectors.mesh34.damping_ratio: [0.1, 0.2]}
            cases: [{connectors.mesh34.damping_ratio: 0.2}]
        """)))
    assert "the same case as case 1 (identical inputs)" in str(exc.value)


def test_running_stats_by_blocks_equal_the_whole():
    x = np.random.default_rng(1).normal(3.0, 2.0, 10_001)
    whole, blocks = RunningStats(), RunningStats()
    whole.add(x)
    for part in np.array_split(x, 7):
        blocks.add(part)
    a, b = whole.result(), blocks.result()
    assert a["mean"] == pytest.approx(x.mean(), rel=1e-13) and a["std"] == pytest.approx(x.std(), rel=1e-12)
    assert a["rms"] == pytest.approx(np.sqrt(np.mean(x ** 2)), rel=1e-12)
    assert (a["min"], a["max"]) == (x.min(), x.max())
    for k in a:
        assert b[k] == pytest.approx(a[k], rel=1e-12)
    assert select(["gear1.theta", "gear1.x", "mesh.force", "wind.speed"], ["*.theta", "mesh*"]) == \
        ["gear1.theta", "mesh.force"]


def test_a_case_on_its_own_ok_and_failed(tmp_path):
    spec = load_sweep(sweep_file(tmp_path, BASIC))
    case = resolve_cases(spec)[0]
    row = run_case(case.payload(spec, None))
    assert row["status"] == "ok", row.get("traceback")
    assert row["samples"] == 16 and row["simulated_time"] == pytest.approx(2e-3)
    assert {"gear3.theta.rms", "mesh34.force.max", "mesh34.dte.mean", "gear4.theta.velocity.std"} <= set(row)
    # a case that passes the file's checks but cannot be built fails alone, its row saying why
    broken = case.payload(spec, None)
    broken["overrides"] = broken["overrides"] + [("connectors.mesh34.between", ["gear3", "gear3"], None, None,
                                                  "--set ")]
    row = run_case(broken)
    assert row["status"] == "failed" and row["error"].startswith("SpecErrors:") and "traceback" in row


def test_import_gearnet_does_not_import_dask_or_pandas():
    code = ("import sys, gearnet, gearnet.sweep, gearnet.cli; gearnet.cli.build_parser(); "
            "print(sorted(m for m in ('dask', 'distributed', 'pandas', 'pyarrow') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_a_missing_extra_is_one_line_and_exit_code_2(monkeypatch, capsys):
    import importlib.util

    from gearnet.cli import main
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pyarrow" else real(name, *a))
    code = main(["sweep", str(ROOT / "sweeps" / "ren2015_smoke.yaml")])
    err = capsys.readouterr().err
    assert code == 2
    assert err == "gearnet sweep: error: sweeps need pyarrow, not installed: pip install 'gearnet[sweep]'\n"


def test_the_bundled_sweeps_resolve():
    from gearnet.sweep.run import resolve_sweep
    seeds = load_sweep(resolve_sweep("ren2015_seeds"))
    cases = resolve_cases(seeds)
    assert len(cases) == 18 and len({c.hash for c in cases}) == 18
    assert {c.values["loads.rotor_torque.wind.mean"] for c in cases} == {"8 m/s", "10 m/s", "12 m/s"}
    assert {c.values["loads.rotor_torque.wind.seed"] for c in cases} == {1, 2, 3, 4, 5, 6}
    assert all(c.run["t_end"] == 630 and c.skip == 30 for c in cases)  # a 600 s analysed window (IEC)
    smoke = resolve_cases(load_sweep(resolve_sweep("ren2015_smoke")))
    assert len(smoke) == 5 and smoke[-1].run["dt"] == pytest.approx(2e-4)


def test_woehler_exponents_of_the_design_loads(tmp_path):
    chosen_text = BASIC.replace("analysis: {skip: 0.5 ms}", "analysis: {skip: 0.5 ms, woehler_exponents: [4, 9]}")
    chosen = resolve_cases(load_sweep(sweep_file(tmp_path, chosen_text)))
    default = resolve_cases(load_sweep(sweep_file(tmp_path, BASIC, "d.yaml")))
    assert chosen[0].exponents == (4.0, 9.0) and default[0].exponents == (3.0, 5.0, 8.0, 10.0)
    assert not {c.hash for c in chosen} & {c.hash for c in default}  # the slopes are an input of the case
    row = run_case(chosen[0].payload(load_sweep(sweep_file(tmp_path, BASIC, "p.yaml")), None))
    assert row["status"] == "ok", row.get("error")
    assert "mesh34.force.DEL_m4" in row and "mesh34.force.DEL_m9" in row and "mesh34.force.DEL_m3" not in row
    with pytest.raises(SpecErrors, match="S-N slope must be positive"):
        resolve_cases(load_sweep(sweep_file(tmp_path, BASIC.replace("analysis: {skip: 0.5 ms}",
                                                                    "analysis: {woehler_exponents: [0]}"), "bad.yaml")))


def test_run_settings_have_the_assemblys_ranges_and_every_case_its_step_count(tmp_path):
    # issue 15: dt 1e-12 s ran for minutes on a worker; now the file is refused before anything runs
    path = sweep_file(tmp_path, BASIC.replace("run: {dt: 1e-5 s, output_dt: 1e-4 s, method: rk4}",
                                              "run: {dt: 1e-12 s, output_dt: 1e-4 s, method: rk4}"))
    with pytest.raises(SpecErrors, match=r"s.yaml:8: run.dt: 1e-12 s is below the minimum of 1e-09 s"):
        load_sweep(path)
    path = sweep_file(tmp_path, BASIC.replace("set: {run.t_end: 2 ms}", "set: {run.t_end: 20000 s}")
                      .replace("run: {dt: 1e-5 s, output_dt: 1e-4 s, method: rk4}",
                               "run: {dt: 1e-8 s, output_dt: 1e-4 s, method: rk4}"),
                      "steps.yaml")
    with pytest.raises(SpecErrors) as exc:
        resolve_cases(load_sweep(path))
    lines = str(exc.value).splitlines()
    assert len(lines) == 6  # the grid's cases; the listed one has its own dt: 1e8 steps
    assert lines[0] == f"{path}:3: case 0 (value=1000 rpm, damping_ratio=0.02): run.dt: t_end / dt = 2e+12 steps, " \
                       f"over the limit of 1e+12: raise dt"  # one limit for every run (gearnet.run_settings)


def test_a_skip_that_leaves_less_than_a_tenth_of_the_run_is_refused(tmp_path):
    # before: silently replaced by 10 % of the run
    for skip, message in (("1.9 ms", "skip.yaml:3: case 0 (value=1000 rpm, damping_ratio=0.02): analysis.skip: "
                                     "0.0019 s must leave at least a tenth of the run (t_end 0.002 s)"),
                          ("5 s", "analysis.skip: 5 s must leave at least a tenth"),
                          ("-1 ms", "analysis.skip: must not be negative")):
        path = sweep_file(tmp_path, BASIC.replace("skip: 0.5 ms", f"skip: {skip}"), "skip.yaml")
        with pytest.raises(SpecErrors, match=re.escape(message)):
            resolve_cases(load_sweep(path))
    assert resolve_cases(load_sweep(sweep_file(tmp_path, BASIC.replace("skip: 0.5 ms", "skip: 1.7 ms"), "ok.yaml")))


def test_woehler_exponents_have_a_physical_range(tmp_path):
    for bad in ("[1e-9]", "[1000]", "[3, 31]", "[0.5]"):
        path = sweep_file(tmp_path, BASIC.replace("analysis: {skip: 0.5 ms}",
                                                  f"analysis: {{woehler_exponents: {bad}}}"), "m.yaml")
        with pytest.raises(SpecErrors, match="every S-N slope must be positive, from 1 to 30"):
            resolve_cases(load_sweep(path))
    from gearnet.analysis.fatigue import FatigueSink
    for bad in ((1e-9,), (1000,), (math.inf,)):
        with pytest.raises(ValueError, match="Woehler exponents must be from 1 to 30"):
            FatigueSink(0.0, exponents=bad)


def test_a_base_that_is_not_an_assembly_file_is_refused_without_quoting_it(tmp_path):
    secret = tmp_path / "notes.txt"
    secret.write_text("root:x:0:0:root:/root:/bin/bash\npassword: hunter2\n")
    one_string = tmp_path / "one.yaml"
    one_string.write_text("helical_pair\n")  # before: read as the bundled assembly of that name
    for base, message in ((secret, "is not an assembly file (.yaml)"),
                          (one_string, "expected an assembly (a mapping of keys at the top of the file)")):
        path = sweep_file(tmp_path, f"base: {base}\n", "b.yaml")
        with pytest.raises(SpecErrors) as exc:
            load_sweep(path)
        assert str(exc.value) == f"{path}:1: base: {str(base)!r}{':' if base == one_string else ''} {message}"
        assert "root:x" not in str(exc.value) and "hunter2" not in str(exc.value)
    bad_yaml = tmp_path / "bad.yaml"
    bad_yaml.write_text("name: x\nbodies: [1\n")
    with pytest.raises(SpecErrors, match=r"bad.yaml:\d+: bodies"):
        load_sweep(sweep_file(tmp_path, f"base: {bad_yaml}\n", "c.yaml"))


def test_huge_values_are_reported_or_kept_as_text(tmp_path):
    big = 10 ** 400  # no float holds it: before, an OverflowError (exit 3)
    path = sweep_file(tmp_path, f"base: ren2015_wind_turbine\ngrid: {{loads.rotor_torque.wind.seed: [{big}, 1]}}\n")
    with pytest.raises(SpecErrors, match=r"s.yaml:2: grid.loads.rotor_torque.wind.seed: about 1e400 is above the "
                                         r"limit of 9223372036854775807"):
        resolve_cases(load_sweep(path))
    path = sweep_file(tmp_path, f"base: helical_pair\nset: {{run.t_end: 2 ms}}\ngrid: {{description: [{big}, 1]}}\n",
                      "d.yaml")
    spec = load_sweep(path)
    cases = resolve_cases(spec)
    per_case, unit = value_columns(cases, spec.varied)["description"]
    assert per_case == {0: str(big), 1: "1"} and unit == ""


def test_a_table_that_cannot_be_written_is_said_before_any_case_runs(tmp_path):
    from gearnet.errors import OutputError
    from gearnet.sweep.run import run_sweep
    path = sweep_file(tmp_path, BASIC)
    folder = tmp_path / "table.parquet"
    folder.mkdir()
    with pytest.raises(OutputError, match="-o .*table.parquet: is a folder; name a file"):
        run_sweep(path, output=folder)
    with pytest.raises(OutputError, match=r"^-o /proc/t.parquet: cannot write a file in /proc: [^\[]+$"):
        run_sweep(path, output="/proc/t.parquet")  # before: the errno text after every case had run
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml", "table.parquet"]  # no probe left


def test_an_ok_case_with_a_non_finite_design_load_fails(tmp_path, monkeypatch):
    import gearnet.analysis.case_loads as case_loads
    spec = load_sweep(sweep_file(tmp_path, BASIC))
    real = case_loads.row_columns

    def infinite(*results):
        columns, units = real(*results)
        columns["mesh34.force.DEL_m10"] = math.inf
        return columns, units

    monkeypatch.setattr(case_loads, "row_columns", infinite)
    row = run_case(resolve_cases(spec)[0].payload(spec, None))
    assert row["status"] == "failed"
    assert row["error"] == "design load mesh34.force.DEL_m10 is inf: not a finite number"


def test_a_stores_folder_that_cannot_be_made_is_said_before_any_case_runs(tmp_path):
    from gearnet.errors import OutputError
    from gearnet.sweep.run import run_sweep
    path = sweep_file(tmp_path, BASIC + "    outputs: {store: true}\n")
    (tmp_path / "t.stores").write_text("a file where the folder goes")
    with pytest.raises(OutputError, match=r"t.stores: File exists$"):
        run_sweep(path, output=tmp_path / "t.parquet")
    assert not (tmp_path / "t.parquet").exists()
