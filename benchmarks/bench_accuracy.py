"""Accuracy against cost on the bundled wind turbine gearbox: the compiled RK4 (fixed step, the
smoothed rectangular mesh wave) and the compiled error-controlled loop with its two pairs,
Dormand-Prince 5(4) (dopri5) and Tsitouras 5(4) (tsit5), their steps ending on the switches of
the true rectangular wave (sharp), or on the smoothed wave, each at the settings that reach a
worst relative RMS error of 1 %, 0.1 % and 0.01 % against a reference run of its own model
(dopri5 at rtol 1e-10; RK4 at 1.25e-6 s is checked against it). RHS: right-hand-side evaluations.
The error is the worst over the DOFs' vibrations and the mesh forces
(gearnet.analysis.step_check.vibration_error). Wall times are measured in the same process, the
methods interleaved, best of --repeats. Prints, asserts nothing.

    python benchmarks/bench_accuracy.py [--t-end 0.2] [--long 20] [--only-long rk4=1.25e-5,tsit5=1e-4]

--long T: also a T-second run of each method at its 0.1 % setting (rk4 on the smoothed wave, the
error-controlled methods on the sharp one), and the RMS and amplitude spectra of the mesh forces
against a reference of the same model (dopri5 at rtol 1e-8, its cost printed). --only-long: skip
the 0.2 s sweep and take the settings given (method=setting; dopri5/tsit5 on the sharp wave,
dopri5s/tsit5s on the smoothed one).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import gearnet  # noqa: E402
from gearnet.analysis.simulate import TABLEAUS, run_dopri, run_rk4  # noqa: E402
from gearnet.analysis.step_check import vibration_error  # noqa: E402
from gearnet.kernel.mesh import mesh_channels_series  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MESHES = ("connectors.mesh12", "connectors.mesh34", "stages.stage1.sun_mesh", "stages.stage1.ring_mesh")
SHARP = [f"{m}.edge=sharp" for m in MESHES]
TARGETS = (1e-2, 1e-3, 1e-4)
RK4_STEPS = tuple(1e-4 / k for k in (2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 25, 32, 40))  # output_dt / integer
RTOLS = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9)


def mesh_forces(cm, times, Y):
    nm = cm.kernel.mesh_k.shape[0]
    force, dte = np.zeros((len(times), nm)), np.zeros((len(times), nm))
    mesh_channels_series(np.ascontiguousarray(times), np.ascontiguousarray(Y), cm.kernel, force, dte)
    return force


def error(cm, times, Y, ref):
    """Worst relative RMS error of the DOFs' vibrations and the mesh forces against ref (times, Y)."""
    n = len(cm.dof_names)
    e_q, _ = vibration_error(Y[:, :n], ref[1][:, :n], cm.dof_names)
    fa, fr = mesh_forces(cm, times, Y), mesh_forces(cm, *ref)
    e_f, _ = vibration_error(fa, fr, [f"m{i}" for i in range(fa.shape[1])])
    return max(e_q, e_f)


def rhs_evaluations(st):
    """RHS evaluations of a run from its steps: rk4 4 a step; the 7-stage FSAL pairs 6 per attempted
    step, one first stage at the start and after each step ended on a switch, one for the start step."""
    if "rejected" not in st:
        return 4 * st["steps"]
    return 6 * (st["steps"] + st["rejected"]) + st["breakpoint_steps"] + 2


def timed(fn, repeats):
    best, out = float("inf"), None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-end", type=float, default=0.2)
    ap.add_argument("--output-dt", type=float, default=1e-4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--long", type=float, default=0.0, help="seconds of the statistics run (0: none)")
    ap.add_argument("--only-long", default=None, help="method=setting,...: the long run alone at these settings")
    ap.add_argument("--ref-rtol", type=float, default=1e-8, help="dopri5 rtol of the long run's references")
    args = ap.parse_args(argv)
    path = ROOT / "assemblies/ren2015_wind_turbine.yaml"
    models = {"smoothed": gearnet.load(path), "sharp": gearnet.load(path, overrides=SHARP)}
    T, out = args.t_end, args.output_dt
    for m in models.values():  # compile / load the kernels
        run_rk4(m.compiled, m.initial_state(), 10 * out, out / 10, out)
        for method in TABLEAUS:
            run_dopri(m.compiled, m.initial_state(), 10 * out, out, rtol=1e-6, method=method)
    if args.only_long:
        names = {"rk4": "rk4 (smoothed)", "dopri5": "dopri5 (sharp)", "tsit5": "tsit5 (sharp)",
                 "dopri5s": "dopri5 (smoothed)", "tsit5s": "tsit5 (smoothed)"}
        runs = [(names[key.strip()], float(value)) for key, value in
                (item.split("=") for item in args.only_long.split(","))]
        long_run(models, runs, args.long or 20.0, out, args.ref_rtol)
        return 0
    refs = {name: run_dopri(m.compiled, m.initial_state(), T, out, rtol=1e-10)[:2] for name, m in models.items()}
    rk4_ref = run_rk4(models["smoothed"].compiled, models["smoothed"].initial_state(), T, 1.25e-6, out)[:2]
    print(f"reference check: rk4 at 1.25e-6 s against dopri5 at rtol 1e-10 (smoothed wave): "
          f"{100 * error(models['smoothed'].compiled, *rk4_ref, refs['smoothed']):.2g} %")
    # (label, model, runner(setting) -> (times, Y, stats)), settings
    def adaptive(method):
        return lambda m, s: (lambda r: (r[0], r[1], r[3]))(
            run_dopri(m.compiled, m.initial_state(), T, out, rtol=s, method=method))
    cases = [("rk4 (smoothed)", "smoothed", RK4_STEPS,
              lambda m, s: run_rk4(m.compiled, m.initial_state(), T, s, out)[:2] + ({"steps": round(T / s)},))]
    cases += [(f"{method} ({wave})", wave, RTOLS, adaptive(method)) for wave in ("smoothed", "sharp")
              for method in TABLEAUS]
    rows = {label: [] for label, *_ in cases}
    # interleaved: setting k of every method, then setting k + 1
    for k in range(max(len(c[2]) for c in cases)):
        for label, model, settings, runner in cases:
            if k >= len(settings):
                continue
            m = models[model]
            wall, (times, Y, stats) = timed(lambda runner=runner, m=m, s=settings[k]: runner(m, s), args.repeats)
            e = error(m.compiled, times, Y, refs[model])
            rows[label].append((settings[k], e, wall, stats))
    print(f"\n{T:g} s of {models['smoothed'].name}, output every {out:g} s; wall: best of {args.repeats}")
    print(f"{'method':20s} {'setting':>9s} {'error %':>9s} {'steps':>7s} {'rejected':>8s} {'RHS':>8s} "
          f"{'h min':>9s} {'h max':>9s} {'RTF':>7s}")
    for label, r in rows.items():
        for s, e, wall, st in r:
            print(f"{label:20s} {s:9.3g} {100 * e:9.3g} {st['steps']:7d} {st.get('rejected', 0):8d} "
                  f"{rhs_evaluations(st):8d} {st.get('h_min') or s:9.3g} {st.get('h_max') or s:9.3g} {T / wall:7.3g}")
    print("\nat each target, the setting with the fewest RHS evaluations that reaches it "
          "(its RHS, rejected steps, real-time factor on one core; error)")
    print(f"{'target':>8s} " + " ".join(f"{label:>40s}" for label in rows))
    best = {}
    for target in TARGETS:
        cells = []
        for label, r in rows.items():
            ok = [(rhs_evaluations(st), s, e, T / wall, st.get("rejected", 0)) for s, e, wall, st in r if e <= target]
            if ok:
                n, s, e, rtf, rej = min(ok)
                best[(label, target)] = (rtf, s)
                cells.append(f"{s:.3g}: {n} RHS, {rej} rej, RTF {rtf:.3g} ({100 * e:.2g} %)")
            else:
                cells.append("not reached")
        print(f"{100 * target:7.3g}% " + " ".join(f"{c:>40s}" for c in cells))
    if args.long:
        runs = [(label, best[(label, 1e-3)][1]) for label in ["rk4 (smoothed)"] + [f"{m} (sharp)" for m in TABLEAUS]
                if (label, 1e-3) in best]
        long_run(models, runs, args.long, out, args.ref_rtol)
    return 0


def spectrum(f, out):
    """Amplitude spectrum (Hann window, amplitude-normalised) of each column's vibration."""
    w = np.hanning(len(f))[:, None]
    return np.fft.rfftfreq(len(f), out), 2 * np.abs(np.fft.rfft((f - f.mean(0)) * w, axis=0)) / w.sum()


def compare(fa, fr, out, f_top):
    """Per mesh: (relative difference of the RMS of the force, of its vibration (the RMS about the
    mean), relative L2 difference of the amplitude spectra over (0, f_top], worst relative
    difference of the reference's 5 largest peaks there (each the maximum within +-2 bins), and the
    relative L2 difference of the Welch amplitude spectral densities (1 s segments) over the band)."""
    from scipy.signal import welch
    rms = np.sqrt((fa ** 2).mean(0)) / np.sqrt((fr ** 2).mean(0)) - 1
    vib = fa.std(0) / fr.std(0) - 1
    freq, Sa = spectrum(fa, out)
    _, Sr = spectrum(fr, out)
    band = (freq > 0) & (freq <= f_top)
    spec = np.sqrt(((Sa[band] - Sr[band]) ** 2).sum(0) / (Sr[band] ** 2).sum(0))
    peaks = []
    idx = np.flatnonzero(band)
    for k in range(fa.shape[1]):
        r = Sr[idx, k]
        is_peak = np.r_[False, (r[1:-1] > r[:-2]) & (r[1:-1] >= r[2:]), False]
        top = idx[is_peak][np.argsort(r[is_peak])[-5:]]
        peaks.append(max(abs(Sa[b - 2:b + 3, k].max() / Sr[b - 2:b + 3, k].max() - 1) for b in top))
    fw, Wa = welch(fa, fs=1 / out, nperseg=int(round(1.0 / out)), axis=0)  # 1 s Hann segments, half overlap
    _, Wr = welch(fr, fs=1 / out, nperseg=int(round(1.0 / out)), axis=0)
    wb = (fw > 0) & (fw <= f_top)
    Aa, Ar = np.sqrt(Wa[wb]), np.sqrt(Wr[wb])  # amplitude spectral densities
    wel = np.sqrt(((Aa - Ar) ** 2).sum(0) / (Ar ** 2).sum(0))
    return rms, vib, spec, np.array(peaks), wel


def long_run(models, runs, T, out, ref_rtol):
    """RMS and amplitude spectra of the mesh forces of a T-second run of each (label, setting) of
    `runs` against a reference of the same model (dopri5 at ref_rtol)."""
    refs = {}
    for model in sorted({label.split("(")[1].rstrip(")") for label, _ in runs}):
        m = models[model]
        t = time.perf_counter()
        times, Y, status, st = run_dopri(m.compiled, m.initial_state(), T, out, rtol=ref_rtol)
        wall = time.perf_counter() - t
        refs[model] = (times, Y)
        print(f"reference, {model} wave: dopri5 at rtol {ref_rtol:g}, {T:g} s in {wall:.0f} s "
              f"(real-time factor {T / wall:.3g}), {st['steps']} steps, {st['rejected']} rejected, "
              f"{rhs_evaluations(st)} RHS; {status}")
    f_mesh = float(np.max(models["smoothed"].compiled.kernel.mesh_freq))
    print(f"\n{T:g} s runs at the 0.1 % settings against the reference of their model: per mesh "
          f"(the model's {models['smoothed'].compiled.kernel.mesh_k.shape[0]} meshes in order), "
          f"the relative difference of the mesh force's RMS, of its RMS about the mean, "
          f"the relative L2 difference of the amplitude spectra over 0-{3 * f_mesh:.0f} Hz (3 x the highest mesh "
          f"frequency), the worst of the 5 main peaks' amplitudes, and the relative L2 difference of the Welch "
          f"amplitude spectral densities (1 s segments) over the same band")
    for label, s in runs:
        method, model = label.split(" (")[0], label.split("(")[1].rstrip(")")
        m = models[model]
        t = time.perf_counter()
        if method == "rk4":
            times, Y = run_rk4(m.compiled, m.initial_state(), T, s, out)[:2]
            st = {"steps": round(T / s)}
        else:
            times, Y, _, st = run_dopri(m.compiled, m.initial_state(), T, out, rtol=s, method=method)
        wall = time.perf_counter() - t
        fa, fr = mesh_forces(m.compiled, times, Y), mesh_forces(m.compiled, *refs[model])
        e = error(m.compiled, times, Y, refs[model])
        del Y
        rms, vib, spec, peaks, wel = compare(fa, fr, out, 3 * f_mesh)
        pct = lambda x: "/".join(f"{100 * v:.2g}" for v in np.abs(x))  # noqa: E731
        print(f"{label:20s} {s:.3g}: RTF {T / wall:.3g} ({wall:.0f} s, {rhs_evaluations(st)} RHS); "
              f"worst error over the run {100 * e:.2g} %")
        print(f"{'':20s} RMS {pct(rms)} %; RMS about the mean {pct(vib)} %; spectrum {pct(spec)} %; "
              f"main peaks {pct(peaks)} %; Welch {pct(wel)} %")


if __name__ == "__main__":
    sys.exit(main())
