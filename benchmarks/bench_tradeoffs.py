"""Speed against accuracy for the model's fast options (timestep, rolling axes); not a test.

For each configuration of the SECR preset (timestep 2 or 4 ms; two rolling axes per joint or one
bending plane) this measures, in one run:

* **free bending**: a 5 s curl (bending servo ramped 0 -> full over 2.5 s, then held) in the
  default scene with ``mj_step`` one call per step; real-time factor from this thread's CPU time
  (``time.thread_time``, less sensitive to other processes than wall time), best of
  ``--repeats``, configurations timed round-robin; the worst pure-rolling violation (rad);
* **grasping with contact**: ``SECR-Grasp-v0`` (cylinder) under the scripted grasp, env steps
  per CPU second and the real-time factor (control step 20 ms);
* **shape accuracy** (``secr_env.analysis.validate.run_validation``, notch plane, 3 frames):
  uniform law without gravity against the log spiral (mean deviation, mm, and the error of the
  fitted ``b`` against ``ln k / psi``); material law with gravity, mean deviation (mm);
* **grasp outcome**: scripted grasp successes over seeds 0..``--seeds``-1 for each object (the
  bending levels were tuned at the 2 ms default).

Run: ``PYTHONPATH=. python benchmarks/bench_tradeoffs.py [--quick] [--json FILE] [--md FILE]``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from typing import Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import secr_env  # noqa: E402, F401
from secr_env._io import write_text_atomic  # noqa: E402
from secr_env.analysis.validate import run_validation  # noqa: E402
from secr_env.model import build_model, preset  # noqa: E402
from secr_env.policies import GraspPolicy  # noqa: E402
from secr_env.sim.robot import RobotIndex  # noqa: E402
from secr_env.tasks.grasp import OBJECTS  # noqa: E402

CONFIGS: dict[str, dict[str, Any]] = {
    "default (2 ms, two axes)": {},
    "4 ms, two axes": {"timestep_s": 0.004},
    "2 ms, one axis": {"rolling_axes": "one"},
    "4 ms, one axis": {"timestep_s": 0.004, "rolling_axes": "one"},
}


def curl_once(overrides: dict[str, Any], sim_s: float = 5.0) -> tuple[float, float]:
    """Real-time factor (CPU time) and worst rolling violation (rad) of a 5 s curl."""
    p = preset("secr", **overrides)
    m = build_model(p, scene=True)
    d = mujoco.MjData(m)
    idx = RobotIndex.from_model(m, p)
    hi, dt = float(m.actuator_ctrlrange[idx.actuator[0], 1]), m.opt.timestep
    n = int(round(sim_s / dt))
    ramp = np.minimum(np.arange(n) * dt / 2.5, 1.0) * hi
    viol = 0.0
    t0 = time.thread_time()
    for i in range(n):
        d.ctrl[[idx.actuator[0], idx.actuator_pole2[0]]] = ramp[i]
        mujoco.mj_step(m, d)
        if i % 25 == 0:
            viol = max(viol, idx.rolling_violation(d))
    cpu = time.thread_time() - t0
    return sim_s / cpu, viol


def grasp_once(overrides: dict[str, Any]) -> float:
    """Real-time factor (CPU time) of one scripted cylinder grasp episode in SECR-Grasp-v0."""
    env = gym.make("SECR-Grasp-v0", object="cylinder", robot=overrides)
    env.reset(seed=0)
    script = GraspPolicy.for_object("cylinder", "secr")
    u = env.unwrapped
    steps, t0 = 0, time.thread_time()
    done = False
    while not done:
        _, _, term, trunc, _ = env.step(script.action_at(u.data.time))
        steps += 1
        done = term or trunc
    cpu = time.thread_time() - t0
    env.close()
    return steps * u.sim.control_dt / cpu


def accuracy(overrides: dict[str, Any], n_frames: int) -> dict[str, float]:
    """Validation numbers (mm, relative) for the uniform law (no gravity) and material law;
    NaN and an ``*_error`` entry where the sweep diverged."""
    out: dict[str, Any] = {}
    try:
        uni = run_validation(
            "secr", stiffness="uniform", gravity=False, n_frames=n_frames, robot_overrides=overrides
        )
        b_err = [abs(f["b_relative_error"]) for f in uni["frames"] if f.get("b_relative_error")]
        out["uniform_mean_deviation_mm"] = uni["averages"]["mean_deviation_mm"]
        out["uniform_b_rel_error_max"] = max(b_err) if b_err else math.nan
    except RuntimeError as exc:  # divergence is a result here, not a crash
        out.update(uniform_mean_deviation_mm=math.nan, uniform_b_rel_error_max=math.nan)
        out["uniform_error"] = str(exc)
    try:
        mat = run_validation("secr", n_frames=n_frames, robot_overrides=overrides)
        out["material_mean_deviation_mm"] = mat["averages"]["mean_deviation_mm"]
    except RuntimeError as exc:
        out["material_mean_deviation_mm"] = math.nan
        out["material_error"] = str(exc)
    return out


def grasp_outcomes(overrides: dict[str, Any], seeds: int) -> dict[str, int]:
    """Scripted grasp successes over seeds 0..seeds-1, per object."""
    out = {}
    for obj in OBJECTS:
        env = gym.make("SECR-Grasp-v0", object=obj, robot=overrides)
        script = GraspPolicy.for_object(obj, "secr")
        wins = 0
        for s in range(seeds):
            env.reset(seed=s)
            done, info = False, {}
            while not done:
                _, _, term, trunc, info = env.step(script.action_at(env.unwrapped.data.time))
                done = term or trunc
            wins += bool(info["is_success"])
        out[obj] = wins
        env.close()
    return out


def run(quick: bool = False, repeats: int = 3, seeds: int = 10) -> dict[str, Any]:
    """Every measurement for every configuration; the first configuration is the baseline."""
    configs = dict(list(CONFIGS.items())[::3]) if quick else CONFIGS
    repeats = 1 if quick else repeats
    rows: dict[str, dict[str, Any]] = {k: {"overrides": v} for k, v in configs.items()}
    for r in rows.values():
        r["curl_rt"], r["grasp_rt"], r["rolling_violation_rad"] = 0.0, 0.0, 0.0
    for _ in range(repeats):  # round-robin, so load from other processes spreads evenly
        for r in rows.values():
            rt, viol = curl_once(r["overrides"])
            r["curl_rt"] = max(r["curl_rt"], rt)
            r["rolling_violation_rad"] = max(r["rolling_violation_rad"], viol)
            r["grasp_rt"] = max(r["grasp_rt"], grasp_once(r["overrides"]))
    for name, r in rows.items():
        print(f"accuracy and grasp outcomes: {name}", flush=True)
        r.update(accuracy(r["overrides"], 1 if quick else 3))
        r["scripted_grasp_successes"] = grasp_outcomes(r["overrides"], 2 if quick else seeds)
    base = next(iter(rows.values()))
    for r in rows.values():
        r["curl_speedup"] = r["curl_rt"] / base["curl_rt"]
        r["grasp_speedup"] = r["grasp_rt"] / base["grasp_rt"]
    return {"mujoco": mujoco.__version__, "seeds": 2 if quick else seeds, "configs": rows}


def _num(x: float, digits: int = 2) -> str:
    return "diverged" if math.isnan(x) else f"{x:.{digits}f}"


def to_markdown(result: dict[str, Any]) -> str:
    n = result["seeds"]
    lines = [
        f"| configuration | free bending x real time | vs default | grasp x real time | "
        f"vs default | rolling violation mrad | uniform-law dev. mm | b error % | "
        f"material-law dev. mm | scripted grasp /{n} (box, mouse, duster, cylinder) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for name, r in result["configs"].items():
        g = r["scripted_grasp_successes"]
        lines.append(
            f"| {name} | {r['curl_rt']:.1f} | {r['curl_speedup']:.2f} | {r['grasp_rt']:.1f} | "
            f"{r['grasp_speedup']:.2f} | {1e3 * r['rolling_violation_rad']:.1f} | "
            f"{_num(r['uniform_mean_deviation_mm'], 3)} | "
            f"{_num(100 * r['uniform_b_rel_error_max'])} | "
            f"{_num(r['material_mean_deviation_mm'])} | {', '.join(str(g[o]) for o in OBJECTS)} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two configurations, one repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--json", help="write the results as JSON (atomically)")
    parser.add_argument("--md", help="write the Markdown table (atomically)")
    args = parser.parse_args()
    result = run(args.quick, args.repeats, args.seeds)
    md = to_markdown(result)
    print(md)
    if args.json:
        write_text_atomic(args.json, json.dumps(result, indent=2) + "\n")
    if args.md:
        write_text_atomic(args.md, md)


if __name__ == "__main__":
    main()
