"""Simulation speed of the generated rolling-disk robot models (not part of the test suite).

What is measured
----------------
Every case builds the robot hanging in the default scene (``build_model(params, scene=True)``,
floor included) and runs a 5 s *curl*: the bending servo command (both its actuators) ramps from
0 to its upper limit over the first 2.5 s and holds for the rest, with ``mujoco.mj_step`` at the
model's own timestep, one Python call per step (the way an environment steps it). Per case:

* warm-up (build + 200 untimed steps), then the 5 s curl from the home state timed with
  ``time.perf_counter``, 3 repeats, best one kept (the machine is shared and noisy); the cases
  are timed round-robin (all cases once, then again, ...) so that load from other processes
  spreads over all of them;
* steps/s, real-time factor (simulated seconds per wall second), ratio to the baseline case
  (SECR preset, gravity on) measured in the same run; also steps per CPU second of this thread
  (``time.thread_time``), which is less sensitive to other processes on a shared machine;
* ``model.nv``, mean number of contacts, constraint rows and solver iterations per step, MuJoCo
  warnings (sum of ``data.warning[i].number``), final curl (sum of the rolling angles about the
  bending axis) and final violation of the pure-rolling equalities. A case is ``unstable`` when
  MuJoCo flags a bad qpos/qvel/qacc (it then resets the state and the curl carries on from the
  reset, so the numbers of that case describe a broken run) and ``starts in contact`` when the
  straight robot already touches something (e.g. a robot longer than the 0.46 m mount height).

Cases: each preset (``secr``, ``ccecr``, ``ccecr_full``) with gravity on and off, the SECR with a
single bending plane (``rolling_axes="one"``), and a disk-count sweep (CCECR with 5/10/20/40 disks,
SECR with 5/10/20). Cases that fail validation or go unstable are reported, not hidden.

A second table profiles the baseline case with MuJoCo's own per-stage timers (``data.timer``;
MuJoCo 4.0.1 records them without a user ``mjcb_time`` callback) and shows the share of the step
time each stage takes, plus the Python-loop overhead (wall time minus MuJoCo's step timer). Where
the timers read zero, it falls back to timing ``mj_step1`` / ``mj_step2`` with ``perf_counter``
and says so in the table heading.

Everything runs on one thread: MuJoCo steps single-threaded (no thread pool is attached), and the
BLAS/OpenMP thread counts are pinned to 1 before numpy is imported. ``--cpu N`` also pins the
process to one core.

Run
---
    cd /work/main && PYTHONPATH=. python benchmarks/bench_model.py [--quick] [--json FILE]

``--quick`` runs only the SECR and CCECR presets with gravity, once each (a smoke run).
``--max-case-s`` (default 30) stops repeating a slow case once its timed runs took that long.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import asdict, dataclass, field  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from secr_env._io import write_text_atomic  # noqa: E402
from secr_env.model import RobotParams, build_model, preset  # noqa: E402
from secr_env.model import names as nm  # noqa: E402
from secr_env.sim.robot import RobotIndex  # noqa: E402

SIM_SECONDS = 5.0
RAMP_SECONDS = 2.5
WARMUP_STEPS = 200
REPEATS = 3
BASELINE = "secr"

# Warnings that mean the state blew up (MuJoCo auto-resets the data when they fire).
_DIVERGENCE_WARNINGS = ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL")


@dataclass(frozen=True)
class Case:
    """One benchmark case: a preset plus parameter overrides."""

    label: str
    variant: str
    overrides: dict[str, Any] = field(default_factory=dict)
    group: str = "preset"


@dataclass
class Result:
    """Measurements of one case (``None`` where the case did not build or run)."""

    label: str
    variant: str
    group: str
    overrides: dict[str, Any]
    status: str = "ok"
    gravity: bool = True
    n_disks: int = 0
    rolling_axes: str = ""
    timestep_s: float = 0.0
    nv: int | None = None
    steps: int | None = None
    build_s: float | None = None
    best_wall_s: float | None = None
    all_wall_s: list[float] = field(default_factory=list)
    best_cpu_s: float | None = None
    steps_per_s: float | None = None
    cpu_steps_per_s: float | None = None
    realtime_factor: float | None = None
    vs_baseline: float | None = None
    mean_ncon: float | None = None
    mean_nefc: float | None = None
    mean_solver_iter: float | None = None
    warnings: int | None = None
    warning_detail: dict[str, int] = field(default_factory=dict)
    initial_ncon: int | None = None
    final_curl_deg: float | None = None
    rolling_violation_rad: float | None = None


def cases(quick: bool) -> list[Case]:
    """The case list; the first one is the baseline."""
    if quick:
        return [Case("secr", "secr"), Case("ccecr", "ccecr")]
    out = [
        Case("secr", "secr"),
        Case("secr, no gravity", "secr", {"gravity": False}),
        Case("ccecr", "ccecr"),
        Case("ccecr, no gravity", "ccecr", {"gravity": False}),
        Case("ccecr_full", "ccecr_full"),
        Case("ccecr_full, no gravity", "ccecr_full", {"gravity": False}),
        Case("secr, rolling_axes=one", "secr", {"rolling_axes": "one"}, group="option"),
    ]
    out += [
        Case(f"ccecr, {n} disks", "ccecr", {"n_disks": n}, group="sweep") for n in (5, 10, 20, 40)
    ]
    out += [Case(f"secr, {n} disks", "secr", {"n_disks": n}, group="sweep") for n in (5, 10, 20)]
    return out


def curl_schedule(model: mujoco.MjModel, n_steps: int) -> np.ndarray:
    """Bending-servo command at every step: linear ramp 0 -> max over 2.5 s, then hold."""
    u_max = float(model.actuator_ctrlrange[0, 1])
    t = np.arange(n_steps) * model.opt.timestep
    return u_max * np.minimum(t / RAMP_SECONDS, 1.0)


def _reset(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    # Home keyframe = straight, untensioned robot; also clears warnings and timers.
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)


def _warning_counts(data: mujoco.MjData) -> dict[str, int]:
    counts = {}
    for name in dir(mujoco.mjtWarning):
        if name.startswith("mjWARN_"):
            n = int(data.warning[int(getattr(mujoco.mjtWarning, name))].number)
            if n:
                counts[name] = n
    return counts


@dataclass(frozen=True)
class CurlRun:
    """One timed curl: wall and CPU seconds, per-step means of contacts, rows, iterations."""

    wall_s: float
    cpu_s: float
    mean_ncon: float
    mean_nefc: float
    mean_solver_iter: float


def bend_ctrl(model: mujoco.MjModel) -> list[int]:
    """``ctrl`` indices of the bending servo (both of its actuators)."""
    return [model.actuator(n).id for n in nm.servo_actuators(0)]


def run_curl(model: mujoco.MjModel, data: mujoco.MjData, ctrl: np.ndarray) -> CurlRun:
    """One timed curl from the home state, one ``mj_step`` per entry of ``ctrl``."""
    _reset(model, data)
    bend = bend_ctrl(model)
    step = mujoco.mj_step
    ncon = nefc = niter = 0
    solver_niter = data.solver_niter
    c0 = time.thread_time()
    t0 = time.perf_counter()
    for u in ctrl:
        data.ctrl[bend] = u
        step(model, data)
        ncon += data.ncon
        nefc += data.nefc
        niter += solver_niter[0]
    wall = time.perf_counter() - t0
    cpu = time.thread_time() - c0
    n = len(ctrl)
    return CurlRun(wall, cpu, ncon / n, nefc / n, float(niter) / n)


@dataclass
class Prepared:
    """A built and warmed-up case, with the timed runs collected so far."""

    result: Result
    params: RobotParams
    model: mujoco.MjModel
    data: mujoco.MjData
    ctrl: np.ndarray
    runs: list[CurlRun] = field(default_factory=list)


def prepare(case: Case) -> Prepared | Result:
    """Build and warm up one case; a case that fails validation or compilation is a Result."""
    res = Result(case.label, case.variant, case.group, dict(case.overrides))
    try:
        params = preset(case.variant, **case.overrides)
    except ValueError as exc:
        res.status = f"invalid: {exc}"
        return res
    res.gravity, res.n_disks = params.gravity, params.n_disks
    res.rolling_axes, res.timestep_s = params.rolling_axes, params.timestep_s
    t0 = time.perf_counter()
    try:
        model = build_model(params, scene=True)
    except Exception as exc:  # noqa: BLE001 - report any compile failure as a result
        res.status = f"build failed: {type(exc).__name__}: {exc}"
        return res
    res.build_s = time.perf_counter() - t0
    data = mujoco.MjData(model)
    n_steps = round(SIM_SECONDS / model.opt.timestep)
    ctrl = curl_schedule(model, n_steps)
    res.nv, res.steps = int(model.nv), n_steps
    _reset(model, data)
    res.initial_ncon = int(data.ncon)
    bend = bend_ctrl(model)
    for u in ctrl[:WARMUP_STEPS]:
        data.ctrl[bend] = u
        mujoco.mj_step(model, data)
    return Prepared(res, params, model, data, ctrl)


def finish(prep: Prepared, repeats: int) -> Result:
    """Fill the result of a timed case from its best run and its final state."""
    res, data, runs = prep.result, prep.data, prep.runs
    n_steps = len(prep.ctrl)
    res.all_wall_s = [r.wall_s for r in runs]
    res.best_wall_s = min(res.all_wall_s)
    res.best_cpu_s = min(r.cpu_s for r in runs)
    res.steps_per_s = n_steps / res.best_wall_s
    res.cpu_steps_per_s = n_steps / res.best_cpu_s
    res.realtime_factor = SIM_SECONDS / res.best_wall_s
    last = runs[-1]
    res.mean_ncon, res.mean_nefc = last.mean_ncon, last.mean_nefc
    res.mean_solver_iter = last.mean_solver_iter

    # The curl is deterministic, so the last repeat's state and warnings stand for all of them.
    res.warning_detail = _warning_counts(data)
    res.warnings = sum(res.warning_detail.values())
    index = RobotIndex.from_model(prep.model, prep.params)
    res.final_curl_deg = math.degrees(float(np.sum(index.rolling_angles(data)[:, -1])))
    res.rolling_violation_rad = index.rolling_violation(data)
    finite = bool(np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel)))
    if not finite or any(w in res.warning_detail for w in _DIVERGENCE_WARNINGS):
        res.status = "unstable"
    elif res.warnings:
        res.status = "warnings"
    if res.initial_ncon:
        res.status += f"; starts in contact ({res.initial_ncon} contacts at home)"
    if len(runs) < repeats:
        res.status += f"; {len(runs)} of {repeats} repeats (slow)"
    return res


def measure_all(case_list: list[Case], repeats: int, max_case_s: float) -> list[Result]:
    """Build and warm up every case, then time them round-robin, ``repeats`` rounds.

    Round-robin spreads each case's repeats over the whole run, so a burst of load from other
    processes hits every case alike instead of spoiling all repeats of one. A case stops
    repeating once its timed runs took ``max_case_s``.
    """
    prepared = [prepare(c) for c in case_list]
    for rnd in range(repeats):
        for prep in prepared:
            if not isinstance(prep, Prepared):
                continue
            if prep.runs and sum(r.wall_s for r in prep.runs) >= max_case_s:
                continue
            prep.runs.append(run_curl(prep.model, prep.data, prep.ctrl))
            if rnd == 0:
                sps = len(prep.ctrl) / prep.runs[0].wall_s
                print(f"  {prep.result.label:<26} {sps:10,.0f} steps/s (round 1)", flush=True)
    results = []
    for prep in prepared:
        if isinstance(prep, Prepared):
            results.append(finish(prep, repeats))
        else:
            print(f"  {prep.label:<26} {prep.status}", flush=True)
            results.append(prep)
    return results


# --- profile ------------------------------------------------------------------------------------

# (label, timer name, indent level). Level-1 rows partition STEP (plus "other"); level-2 rows
# partition their parent (POSITION, POS_COLLISION).
_PROFILE_ROWS = (
    ("position (fwdPosition)", "mjTIMER_POSITION", 1),
    ("kinematics + tendons + transmission", "mjTIMER_POS_KINEMATICS", 2),
    ("inertia (CRB + factor M)", "mjTIMER_POS_INERTIA", 2),
    ("collision", "mjTIMER_POS_COLLISION", 2),
    ("broad phase", "mjTIMER_COL_BROAD", 3),
    ("narrow phase", "mjTIMER_COL_NARROW", 3),
    ("make constraints", "mjTIMER_POS_MAKE", 2),
    ("project constraints", "mjTIMER_POS_PROJECT", 2),
    ("velocity (passive, RNE bias)", "mjTIMER_VELOCITY", 1),
    ("actuation", "mjTIMER_ACTUATION", 1),
    ("constraint solver", "mjTIMER_CONSTRAINT", 1),
    ("integrator (implicit derivs + factor + advance)", "mjTIMER_ADVANCE", 1),
)


def _timer_stages(data: mujoco.MjData) -> list[dict[str, Any]]:
    stages = []
    for label, name, level in _PROFILE_ROWS:
        if hasattr(mujoco.mjtTimer, name):  # the timer set differs between MuJoCo versions
            t = data.timer[int(getattr(mujoco.mjtTimer, name))]
            stages.append(
                {
                    "label": label,
                    "timer": name,
                    "level": level,
                    "duration_s": float(t.duration),
                    "number": int(t.number),
                }
            )
    return stages


def _split_curl(
    model: mujoco.MjModel, data: mujoco.MjData, ctrl: np.ndarray
) -> tuple[float, float, float]:
    """Fallback profile: the curl with mj_step1 / mj_step2 timed separately (perf_counter)."""
    _reset(model, data)
    bend = bend_ctrl(model)
    clock = time.perf_counter
    t1 = t2 = 0.0
    t0 = clock()
    for u in ctrl:
        a = clock()
        mujoco.mj_step1(model, data)  # position, velocity, their sensors
        b = clock()
        data.ctrl[bend] = u
        c = clock()
        mujoco.mj_step2(model, data)  # actuation, acceleration, constraint, integrator
        t1 += b - a
        t2 += clock() - c
    return clock() - t0, t1, t2


def profile(variant: str, repeats: int, use_timers: bool = True) -> dict[str, Any]:
    """Per-stage share of mj_step time for one preset's curl.

    From MuJoCo's own timers (``data.timer``) when they record; when they read zero (or with
    ``use_timers=False``) from timing ``mj_step1`` and ``mj_step2`` separately instead.
    """
    params = preset(variant)
    model = build_model(params, scene=True)
    data = mujoco.MjData(model)
    ctrl = curl_schedule(model, round(SIM_SECONDS / model.opt.timestep))
    best: dict[str, Any] | None = None
    for _ in range(repeats + 1):  # the first pass is the warm-up
        run: dict[str, Any] = {"variant": variant, "steps": len(ctrl)}
        step = None
        if use_timers:
            run["wall_s"] = run_curl(model, data, ctrl).wall_s  # resets data, hence the timers
            step = data.timer[int(mujoco.mjtTimer.mjTIMER_STEP)]
        if step is not None and step.number > 0 and step.duration > 0.0:
            run["source"] = "MuJoCo timers, data.timer"
            run["step_s"] = float(step.duration)
            run["stages"] = _timer_stages(data)
        else:
            wall, t1, t2 = _split_curl(model, data, ctrl)
            run["source"] = (
                "perf_counter around mj_step1 / mj_step2 (MuJoCo timers off or reading zero)"
            )
            run["wall_s"] = wall
            run["step_s"] = t1 + t2
            run["stages"] = [
                {"label": "mj_step1 (position, velocity, sensors)", "level": 1, "duration_s": t1},
                {
                    "label": "mj_step2 (actuation, constraint solver, integrator)",
                    "level": 1,
                    "duration_s": t2,
                },
            ]
        if best is None or run["wall_s"] < best["wall_s"]:
            best = run
    assert best is not None
    return best


def profile_table(prof: dict[str, Any]) -> str:
    """Markdown table: microseconds per step and share of the step time for each stage."""
    n = prof["steps"]
    step_s = prof["step_s"]
    lines = [
        "| stage | us/step | share of mj_step |",
        "|---|---:|---:|",
    ]

    def row(label: str, seconds: float, level: int) -> None:
        pad = "&nbsp;&nbsp;" * (level - 1) + ("- " if level > 1 else "")
        share = 100.0 * seconds / step_s
        lines.append(f"| {pad}{label} | {1e6 * seconds / n:.1f} | {share:.1f} % |")

    level1 = 0.0
    for stage in prof["stages"]:
        row(stage["label"], stage["duration_s"], stage["level"])
        if stage["level"] == 1:
            level1 += stage["duration_s"]
    if "timer" in prof["stages"][0]:
        row("other (sensors, fwdAcceleration, checks)", step_s - level1, 1)
    lines.append(f"| **mj_step total** | **{1e6 * step_s / n:.1f}** | 100.0 % |")
    py = prof["wall_s"] - step_s
    lines.append(
        f"| Python loop overhead (wall - step time) | {1e6 * py / n:.1f} | "
        f"{100.0 * py / step_s:.1f} % |"
    )
    lines.append(
        f"| wall time per step (perf_counter) | {1e6 * prof['wall_s'] / n:.1f} | "
        f"{100.0 * prof['wall_s'] / step_s:.1f} % |"
    )
    return "\n".join(lines)


# --- output -------------------------------------------------------------------------------------


def _fmt(x: float | None, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def results_table(results: list[Result]) -> str:
    """Markdown table of all cases."""
    head = (
        "| case | nv | dt ms | steps/s | x real time | vs baseline | steps/CPU-s | contacts "
        "| constraint rows | solver iters | warnings | curl deg | rolling viol mrad | status |"
    )
    lines = [head, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in results:
        viol = None if r.rolling_violation_rad is None else 1e3 * r.rolling_violation_rad
        status = r.status.replace("|", "/")
        if r.warning_detail:
            status += " (" + ", ".join(f"{k[7:]}={v}" for k, v in r.warning_detail.items()) + ")"
        dt = 1e3 * r.timestep_s if r.timestep_s else None
        lines.append(
            f"| {r.label} | {_fmt(r.nv, 'd')} | {_fmt(dt, '.1f')} | "
            f"{_fmt(r.steps_per_s, ',.0f')} | {_fmt(r.realtime_factor, '.1f')} | "
            f"{_fmt(r.vs_baseline, '.2f')} | {_fmt(r.cpu_steps_per_s, ',.0f')} | "
            f"{_fmt(r.mean_ncon, '.2f')} | "
            f"{_fmt(r.mean_nefc, '.1f')} | {_fmt(r.mean_solver_iter, '.2f')} | "
            f"{_fmt(r.warnings, 'd')} | {_fmt(r.final_curl_deg, '.0f')} | {_fmt(viol, '.2f')} | "
            f"{status} |"
        )
    return "\n".join(lines)


def environment() -> dict[str, Any]:
    """Machine and library versions, for the JSON record."""
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    affinity = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    return {
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "affinity": affinity,
        "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="SECR and CCECR with gravity, once")
    parser.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    parser.add_argument("--repeats", type=int, default=None, help="timed repeats (default 3)")
    parser.add_argument("--cpu", type=int, default=None, help="pin the process to this core")
    parser.add_argument(
        "--max-case-s",
        type=float,
        default=30.0,
        help="stop repeating a case once its timed runs took this long (default 30 s)",
    )
    args = parser.parse_args(argv)
    repeats = args.repeats if args.repeats is not None else (1 if args.quick else REPEATS)
    if repeats < 1:
        parser.error("--repeats must be >= 1")
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})

    t_start = time.perf_counter()
    env = environment()
    print(
        f"MuJoCo {env['mujoco']}, Python {env['python']}, {env['cpu']} "
        f"({env['cpu_count']} CPUs, affinity {env['affinity']}); "
        f"{SIM_SECONDS:g} s curl, best of {repeats}, single thread\n"
    )

    results = measure_all(cases(args.quick), repeats, args.max_case_s)
    base = next((r for r in results if r.label == BASELINE and r.steps_per_s), None)
    for r in results:
        if base is not None and r.steps_per_s:
            r.vs_baseline = r.steps_per_s / base.steps_per_s  # type: ignore[operator]

    print("\n## Steps per second, 5 s curl\n")
    print(results_table(results))

    prof = profile(BASELINE, repeats)
    print(f"\n## Where the time goes: {BASELINE} preset, gravity on ({prof['source']})\n")
    print(profile_table(prof))

    total = time.perf_counter() - t_start
    if base is not None:
        target = 50.0
        verdict = "meets" if base.realtime_factor >= target else "misses"  # type: ignore[operator]
        print(
            f"\nSECR preset: {base.realtime_factor:.1f}x real time "
            f"({verdict} the {target:g}x target). Total benchmark wall time {total:.1f} s."
        )
    if args.json:
        record = {
            "environment": env,
            "sim_seconds": SIM_SECONDS,
            "ramp_seconds": RAMP_SECONDS,
            "warmup_steps": WARMUP_STEPS,
            "repeats": repeats,
            "baseline": BASELINE,
            "results": [asdict(r) for r in results],
            "profile": prof,
            "total_wall_s": total,
        }
        write_text_atomic(args.json, json.dumps(record, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
