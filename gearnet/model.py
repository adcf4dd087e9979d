"""The assembled drivetrain: spec -> graph -> kinematics -> layout -> compiled model, and the
analyses run on it (static, modes, simulate)."""
from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from .analysis.modal import Modes, modal_analysis
from .analysis.static import StaticResult, solve_static, static_loads
from .assembly.graph import validate
from .assembly.kinematics import nominal_speeds
from .assembly.layout import Layout
from .assembly.lower import CompiledModel, lower
from .assembly.parse import Spec, load_spec
from .model_info import ModelInfo
from .results import Results
from .analysis.simulate import make_results, run_adaptive, run_rk4



class Model:
    """One drivetrain, assembled and compiled. Immutable; runs keep their own state."""

    def __init__(self, spec: Spec, errors: list | None = None):
        self.spec = spec
        self.graph = validate(spec, errors)
        self.speeds = nominal_speeds(spec)
        self.layout = Layout(spec.bodies, self.speeds)
        self.compiled = self._compile_with_loaded_flanks()

    def _compile_with_loaded_flanks(self) -> CompiledModel:
        """Lowering choices that follow the static load (the loaded flank of each `auto` mesh
        follows the transmitted torque): lower, solve, revise, until nothing changes."""
        connectors = self.spec.connectors
        choices = {n: c.initial_choice(self.spec.bodies) for n, c in connectors.items()}
        choices = {n: v for n, v in choices.items() if v is not None}
        cm = lower(self.spec, self.layout, choices)
        for _ in range(4):
            if not choices:
                break
            loads = static_loads(cm, solve_static(cm).q)
            revised = {n: connectors[n].revised_choice(v, loads) for n, v in choices.items()}
            if revised == choices:
                break
            choices = revised
            cm = lower(self.spec, self.layout, choices)
        return cm

    # --- naming -------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def dof_names(self) -> list:
        return self.compiled.dof_names

    @property
    def n_dofs(self) -> int:
        return len(self.dof_names)

    def body_positions(self) -> dict:
        """{body: (x, y)} nominal centres in the inertial plane at t = 0, m (for schematics)."""
        from .assembly.placement import body_positions
        return body_positions(self.spec)

    def characteristic_frequencies(self) -> dict:
        """name -> Hz: every shaft speed (`<body>.shaft`) and each connector's own frequencies
        (`<mesh>.mesh`, `<bearing>.cage`, `<bearing>.vc`, ...)."""
        out = {f"{name}.shaft": abs(w) / (2 * math.pi) for name, w in self.speeds.items()}
        for name, con in self.spec.connectors.items():
            out.update({f"{name}.{key}": float(f) for key, f in con.frequencies(self.layout).items()})
        return out

    # --- analyses ----------------------------------------------------------------------------
    @cached_property
    def _static(self) -> StaticResult:
        return solve_static(self.compiled)

    def static(self) -> StaticResult:
        """Static equilibrium under the mean load (mesh and support loads, planet load sharing)."""
        return self._static

    def modes(self) -> Modes:
        """Natural frequencies and mode shapes, linearised at the static operating point."""
        return modal_analysis(self.compiled, self._static.q)

    def initial_state(self, initial="static") -> np.ndarray:
        n = self.n_dofs
        y0 = np.zeros(2 * n)
        if initial == "static":
            y0[:n] = self._static.q
        elif initial != "rest":
            raise ValueError("initial is 'static' or 'rest'")
        return y0

    def simulate(self, t_end, dt=1e-5, output_dt=None, method="rk4", initial="static", y0=None,
                 progress=None, rtol=1e-8, atol=None) -> Results:
        """Integrate from the static equilibrium (default) to t_end.

        method 'rk4': compiled fixed step dt, output every output_dt (a multiple of dt).
        Otherwise a scipy solve_ivp method ('DOP853', 'RK45', 'Radau', 'LSODA'), output every output_dt.
        """
        y0 = self.initial_state(initial) if y0 is None else np.asarray(y0, dtype=float)
        output_dt = output_dt or dt
        if method == "rk4":
            times, Y, status = run_rk4(self.compiled, y0, t_end, dt, output_dt, progress=progress)
        else:
            times, Y, status = run_adaptive(self.compiled, y0, t_end, output_dt, method=method, rtol=rtol, atol=atol)
        meta = {"model": self.name, "file": self.spec.file, "method": method, "dt": dt, "output_dt": output_dt,
                "characteristic_frequencies": self.characteristic_frequencies()}
        results = make_results(self.compiled, times, Y, status, meta)
        results.info = ModelInfo.from_model(self)  # what a sink needs besides the samples
        return results


def load(source, overrides=None) -> Model:
    """Assemble a drivetrain from a YAML file (or a dict with the same layout).

    `overrides` change keys as editing the file would: `["loads.rotor_torque.wind.seed=3"]` (the
    command line's `--set`) or `{"loads.rotor_torque.wind.mean": "9 m/s"}` (gearnet.input.overrides).
    Every problem in the file is reported at once (SpecErrors), parse and graph problems alike.
    """
    errors: list = []
    spec = load_spec(source, errors=errors, overrides=overrides)
    return Model(spec, errors)
