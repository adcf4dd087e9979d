"""The assembled drivetrain: spec -> graph -> kinematics -> layout -> compiled model, and the
analyses run on it (static, modes, simulate)."""
from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from .analysis.modal import Modes, modal_analysis
from .analysis.simulate import BLOCK_SAMPLES, MAX_OUTPUT_BYTES, check_steps, run_blocks
from .analysis.static import StaticResult, solve_static, static_loads
from .analysis.stream import Collect, RunSummary, stream_run
from .assembly.graph import build_graph, validate
from .assembly.kinematics import nominal_speeds
from .assembly.lower import CompiledModel, lower
from .assembly.parse import Spec, load_spec
from .layout import Layout
from .output.model_info import ModelInfo
from .output.results import Results
from .output.selection import run_channels


class Model:
    """One drivetrain, assembled and compiled. Immutable; runs keep their own state."""

    def __init__(self, spec: Spec, errors: list | None = None):
        self.spec = spec
        validate(spec, errors)
        self.speeds = nominal_speeds(spec)
        self.layout = Layout(spec.bodies, self.speeds)
        self.compiled = self._compile_with_loaded_flanks()
        self._check_outputs()
        self._check_lubrication()

    def _check_lubrication(self) -> None:
        """SpecErrors for a given oil too thin for a rated bearing at its nominal speed (ISO 281's kappa >= 0.1)."""
        from .analysis.modified_life import kappa_problems
        problems = kappa_problems(self.spec, self.speeds)
        if problems:
            from .errors import SpecErrors
            raise SpecErrors(problems)

    def _check_outputs(self) -> None:
        """SpecErrors, located at outputs.channels, for a pattern that matches no channel."""
        where = self.spec.outputs.get("where")
        if self.spec.outputs.get("channels") and where is not None:
            try:
                self.output_selection(self.spec.outputs["channels"])
            except KeyError as exc:
                from .errors import SpecError, SpecErrors
                raise SpecErrors([SpecError(exc.args[0], *where)]) from None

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
            static = solve_static(cm)
            loads = static_loads(cm, static.q)
            revised = {n: connectors[n].revised_choice(v, loads) for n, v in choices.items()}
            if revised == choices:
                self.__dict__["_static"] = static  # the final model's static state: `_static` need not solve again
                break
            choices = revised
            cm = lower(self.spec, self.layout, choices)
        return cm

    @cached_property
    def graph(self):
        """The component graph (networkx.MultiGraph: bodies and the ground as nodes, every connector an
        edge keyed by its name), built when first asked for (gearnet.assembly.graph)."""
        return build_graph(self.spec)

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

    @property
    def assumed(self) -> list:
        """The assumed inputs (gearnet.input.assumed.Assumption): the components' `assumed:` keys and
        the defaults the code supplied (note_assumed), in the order they were met."""
        return self.spec.assumed

    def life_rating(self, connector: str) -> dict | None:
        """A connector's life rating (its `life_rating()`), with a rated bearing's ISO 281 modified-life
        inputs under "modified" (gearnet.analysis.modified_life.modified_inputs); None if it has none."""
        con = self.spec.connectors[connector]
        rating = con.life_rating() if callable(getattr(con, "life_rating", None)) else None
        if rating and rating.get("dynamic_load_rating"):
            from .analysis.modified_life import modified_inputs
            rating = {**rating, "modified": modified_inputs(rating, getattr(self.spec, "lubrication", None))}
        return rating

    def gear_rating_inputs(self) -> dict:
        """{mesh: its ISO 6336 rating inputs} (gearnet.analysis.gear_inputs.rating_inputs)."""
        from .analysis.gear_inputs import rating_inputs
        return rating_inputs(self)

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

    def load_sharing(self) -> list:
        """Each planetary stage's load sharing at the static solve, per kind of planet mesh (sun-planet,
        ring-planet): [gearnet.physics.load_sharing.Sharing], its `k_gamma` the largest planet's mesh
        force over the mean."""
        from .physics.load_sharing import static_sharing
        return static_sharing(self.spec.stages.values(), self._static.mesh_force)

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

    def run_settings(self, t_end=None, dt=None, output_dt=None, method=None, rtol=None, atol=None, labels=None):
        """The settings of a run (gearnet.run_settings): these arguments, else the assembly's `run:`
        section, else the defaults (dopri5 at rtol 1e-5). RunSettingsError (a ValueError) naming a
        bad argument (as `labels` names them: {"dt": "--dt"}, else "dt="); SpecError locating a
        bad value of the file, or a t_end past the end of a load's file (gearnet.assembly.run_length)."""
        from .assembly.run_length import check_run_length
        from .run_settings import resolve_run_settings
        given = {"t_end": t_end, "dt": dt, "output_dt": output_dt, "method": method, "rtol": rtol, "atol": atol}
        settings = resolve_run_settings(self.spec.run, given, file_where=self.spec.run_where, labels=labels)
        check_run_length(self.spec, settings.t_end, settings.sources.get("t_end", ""))
        return settings

    def simulate(self, t_end=None, dt=None, output_dt=None, method=None, initial="static", y0=None,
                 progress=None, rtol=None, atol=None, channels=None, settings=None) -> Results:
        """Integrate from the static equilibrium (default) to t_end; the whole output in memory.

        The run settings (t_end, dt, output_dt, method, rtol, atol) are resolved by `run_settings`:
        these arguments, else the assembly's run section, else the defaults; `settings` (a
        gearnet.run_settings.RunSettings) gives them resolved. The methods (gearnet.run_settings.METHODS):
        'dopri5' (the default): compiled error-controlled Dormand-Prince 5(4) (rtol, default 1e-5;
        atol, m and rad, default rtol * 1e-5, velocities scaled by the highest mesh frequency:
        simulate's absolute_tolerances), steps ending on the switches of sharp rectangular mesh
        waves; it takes no dt (refused). 'tsit5': the same loop with the Tsitouras 5(4) pair.
        'rk4': compiled fixed step dt, output every output_dt (a multiple of dt).
        A scipy solve_ivp method ('DOP853', 'RK45', 'Radau', 'LSODA'; rtol default 1e-8).
        channels: output channel patterns (gearnet.output.channels; None: all). `stream` writes a run of
        any length to sinks instead.
        """
        summary = self.stream(t_end, [Collect()], dt=dt, output_dt=output_dt, method=method, initial=initial,
                              y0=y0, progress=progress, rtol=rtol, atol=atol, channels=channels, in_memory=True,
                              settings=settings)
        results = summary.closed[0]
        results.meta = summary.meta
        return results

    def stream(self, t_end, sinks, dt=None, output_dt=None, method=None, initial="static", y0=None,
               progress=None, rtol=None, atol=None, channels="outputs", in_memory=False,
               block_samples=BLOCK_SAMPLES, settings=None, blocks=None, info=None) -> RunSummary:
        """Integrate as `simulate` does, writing the output to `sinks` (gearnet.output.sink.Sink) block
        by block as it is computed: memory does not grow with t_end (rk4, dopri5, tsit5; a scipy
        method's output is held whole). channels: patterns, None for all, or "outputs": the assembly's outputs section
        and the defaults by run length (gearnet.output.selection.run_channels). Returns the RunSummary
        (status, samples, what each sink's close returned). `blocks`: the run's blocks integrated
        elsewhere (a lane of a batch: gearnet.analysis.simulate_batch), y0 then unused. `info`: this
        model's ModelInfo.from_model made already (a sweep's case has it: its modal analysis once)."""
        if settings is None:
            s = self.run_settings(t_end, dt, output_dt, method, rtol, atol)
        elif any(v is not None for v in (dt, output_dt, method, rtol, atol)) or t_end not in (None, settings.t_end):
            raise ValueError("give the run's settings resolved (settings=) or as arguments, not both")
        else:
            s = settings
        if isinstance(channels, str) and channels == "outputs":
            channels = run_channels(None, self.spec.outputs, s.t_end)
        y0 = self.initial_state(initial) if y0 is None else np.asarray(y0, dtype=float)
        if in_memory:
            check_steps(s.t_end, s.dt or s.output_dt, s.output_dt, len(y0))
        if blocks is None:
            blocks = run_blocks(self.compiled, y0, s, progress, int(MAX_OUTPUT_BYTES) if in_memory else block_samples)
        meta = {"model": self.name, "file": self.spec.file, "method": s.method, "dt": s.dt, "output_dt": s.output_dt,
                **({"rtol": s.rtol, "atol": s.atol} if s.entry.adaptive else {}),
                "t0": 0.0, "t_end": s.t_end, "characteristic_frequencies": self.characteristic_frequencies()}
        info = ModelInfo.from_model(self) if info is None else info
        select = self.output_selection(channels, info)
        if select is not None:
            meta["channels"] = select.names
        return stream_run(self.compiled, info, meta, blocks, sinks, select, background=not in_memory)

    def output_names(self, patterns) -> list:
        """The channel names `patterns` select, leaving out those that match nothing (a sweep's
        patterns span cases of other models): exact names for `stream(channels=...)`."""
        from .output.channels import TIME, select
        return [TIME, *select(self.output_layout().names, patterns, strict=False)]

    def output_layout(self, info=None):
        """The channels of this model's runs (gearnet.output.channels.Layout), from its components'
        declarations (gearnet.output.declared): no run."""
        from .output.channels import Layout
        from .output.model_info import declared_channel_infos
        return Layout.declared(self.dof_names, declared_channel_infos(self) if info is None else info.channels, info)

    def output_selection(self, patterns, info=None):
        """The OutputSelection of channel patterns (gearnet.output.selection; None: every channel, no cut);
        KeyError naming a pattern that matches nothing, before any work."""
        if patterns is None:
            return None
        from .output.selection import output_selection
        return output_selection(self.output_layout(info), patterns)


def load(source, overrides=None) -> Model:
    """Assemble a drivetrain from a YAML file (or a dict with the same layout).

    `overrides` change keys as editing the file would: `["loads.rotor_torque.wind.seed=3"]` (the
    command line's `--set`) or `{"loads.rotor_torque.wind.mean": "9 m/s"}` (gearnet.input.overrides).
    Every problem in the file is reported at once (SpecErrors), parse and graph problems alike.
    """
    errors: list = []
    spec = load_spec(source, errors=errors, overrides=overrides)
    return Model(spec, errors)
