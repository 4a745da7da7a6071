"""How the cost grows: disks, parallel environments, workers, and memory per environment.

Sections (each timed with ``time.perf_counter``, best of ``repeats``, in one process unless
it says workers):

* **disks**: steps/s of the bare model (robot in the scene, one ``mj_step`` per Python call,
  ``bench_model.run_curl``) over the first ``sweep_sim_s`` seconds of the benchmark curl
  (bending command ramped over 2.5 s), for 5-40 disks making up *the same robot*: the CCECR
  stays 200 mm long (rolling radius 100 mm / N), the SECR keeps its cone (outer radius 22 mm
  -> 6.3 mm over 248.6 mm: ``k = (6.28 / 22)^(1 / (N - 1))``, rolling radius from the length),
  and the notch angle is the preset's total curl over N - 1 joints. Adding the preset's own disks
  instead makes the robot longer (a 40-disk CCECR is 0.8 m and starts buried in the floor under
  the 0.46 m mount, and a 40-disk SECR ends in a 0.1 mm disk); ``bench_model.py`` measures that
  sweep. Cases that fail to build or go unstable are reported, not dropped. The ratio is to the
  10-disk preset, measured in the same run.
* **workers**: per environment id, env steps/s of ``gymnasium.make_vec`` with 1 environment
  (``sync``) and 2 environments in 2 worker processes (``async``), random actions, summed over
  the environments.
* **parallel envs**: for one id, env steps/s as the number of environments grows (``sync`` in
  one process, ``async`` with one worker process per environment). The machine has
  ``os.cpu_count()`` cores; beyond that, workers only share them.
* **memory**: resident set size (``VmRSS`` of ``/proc/<pid>/status``) added per environment
  instance created in this process (``gym.make`` + ``reset``), and the RSS of one async worker
  process (which also holds its own Python, numpy and MuJoCo).

Run: ``PYTHONPATH=. python benchmarks/bench_scaling.py [--quick] [--json FILE]``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import gc  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_model  # noqa: E402

import secr_env  # noqa: E402
from secr_env.model import RobotParams, build_model, preset  # noqa: E402

CCECR_DISKS = (5, 10, 15, 20, 30, 40)
SECR_DISKS = (5, 10, 15, 20, 30, 40)
PARALLEL_ENVS = (1, 2, 4)


def rss_bytes(pid: int | str = "self") -> int:
    """Resident set size of a process from ``/proc/<pid>/status`` (VmRSS), bytes."""
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("VmRSS not found")  # pragma: no cover - Linux always has it


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far, s (``/proc/<pid>/stat``, clock ticks)."""
    with open(f"/proc/{pid}/stat", encoding="ascii") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


# --- disks ---------------------------------------------------------------------------------


def same_robot(variant: str, n_disks: int) -> RobotParams:
    """The preset's robot (length, taper, total curl) made of ``n_disks`` disks."""
    base = preset(variant)
    # Same total curl over more (or fewer) joints, within the validated range (<= 90 deg).
    total_notch = base.notch_angle_rad * base.n_joints
    notch = min(total_notch / (n_disks - 1), math.pi / 2)
    if base.k == 1.0:
        return base.replace(
            n_disks=n_disks,
            rolling_radius_m=base.length_m() / (2.0 * n_disks),
            notch_angle_rad=notch,
        )
    # Same cone: the last disk keeps the preset's outer radius, the chain keeps its length.
    k = (base.outer_radii_m()[-1] / base.outer_radius_m) ** (1.0 / (n_disks - 1))
    r0 = base.length_m() * (1.0 - k) / (2.0 * (1.0 - k**n_disks))
    return base.replace(n_disks=n_disks, k=k, rolling_radius_m=r0, notch_angle_rad=notch)


def disk_case(variant: str, n_disks: int, sim_s: float, repeats: int) -> dict[str, Any]:
    """steps/s of one disk count over the first ``sim_s`` s of the curl (or why it failed)."""
    row: dict[str, Any] = {"variant": variant, "n_disks": n_disks, "status": "ok"}
    try:
        params = same_robot(variant, n_disks)
        model = build_model(params)
    except Exception as exc:  # noqa: BLE001 - report the failure as a row
        row["status"] = f"does not build: {type(exc).__name__}: {exc}"
        return row
    data = mujoco.MjData(model)
    n_steps = round(bench_model.SIM_SECONDS / model.opt.timestep)
    ctrl = bench_model.curl_schedule(model, n_steps)[: max(1, round(sim_s / model.opt.timestep))]
    bench_model.run_curl(model, data, ctrl[: min(200, len(ctrl))])  # warm-up
    runs = [bench_model.run_curl(model, data, ctrl) for _ in range(repeats)]
    best = min(runs, key=lambda r: r.wall_s)
    bad = any(
        data.warning[int(getattr(mujoco.mjtWarning, w))].number
        for w in ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL")
    )
    row.update(
        nv=int(model.nv),
        length_m=params.length_m(),
        tip_outer_radius_mm=1e3 * params.outer_radii_m()[-1],
        k=params.k,
        notch_deg=float(np.degrees(params.notch_angle_rad)),
        steps=len(ctrl),
        steps_per_s=len(ctrl) / best.wall_s,
        cpu_steps_per_s=len(ctrl) / min(r.cpu_s for r in runs),
        realtime_factor=len(ctrl) * model.opt.timestep / best.wall_s,
        mean_nefc=best.mean_nefc,
        mean_ncon=best.mean_ncon,
    )
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    if data.ncon:
        row["status"] = f"starts in contact ({data.ncon} contacts: longer than the mount height)"
    if bad or not np.all(np.isfinite(data.qpos)):
        row["status"] = "unstable"
    return row


def disk_sweep(quick: bool, sim_s: float, repeats: int) -> list[dict[str, Any]]:
    """Rows for both variants; ``vs_10_disks`` is the ratio of steps/s to the 10-disk preset."""
    plan = [("ccecr", n) for n in ((5, 10) if quick else CCECR_DISKS)]
    plan += [("secr", n) for n in ((10,) if quick else SECR_DISKS)]
    rows = []
    for variant, n in plan:
        row = disk_case(variant, n, sim_s, repeats)
        rows.append(row)
        sps = row.get("steps_per_s")
        print(
            f"  {variant} {n:3d} disks: "
            + (f"{sps:10,.0f} steps/s" if sps else "-")
            + f"  {row['status']}",
            flush=True,
        )
    for row in rows:
        base = next(
            (r for r in rows if r["variant"] == row["variant"] and r["n_disks"] == 10), None
        )
        if base and base.get("steps_per_s") and row.get("steps_per_s"):
            row["vs_10_disks"] = row["steps_per_s"] / base["steps_per_s"]
    return rows


# --- vector environments ---------------------------------------------------------------------


def vec_rate(env_id: str, num_envs: int, mode: str, steps: int, repeats: int) -> dict[str, Any]:
    """Env steps/s (summed over environments) of ``gym.make_vec``; also worker RSS (async)."""
    venv = gym.make_vec(f"secr_env:{env_id}", num_envs=num_envs, vectorization_mode=mode)
    try:
        venv.reset(seed=0)
        venv.action_space.seed(0)
        n = max(1, steps // num_envs)
        actions = [venv.action_space.sample() for _ in range(n)]
        for a in actions[: min(20, n)]:  # warm-up: workers' first steps, caches
            venv.step(a)
        procs = getattr(venv.unwrapped, "processes", None) or []
        walls, cpus = [], []
        for _ in range(repeats):
            # CPU time of this process plus every worker: steadier than wall time when other
            # jobs share the cores (it still counts the pipes' and pickling's work).
            c0 = time.process_time() + sum(cpu_seconds(p.pid) for p in procs)
            t0 = time.perf_counter()
            for a in actions:
                venv.step(a)
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() + sum(cpu_seconds(p.pid) for p in procs) - c0)
        out = {
            "id": env_id,
            "num_envs": num_envs,
            "mode": mode,
            "env_steps": n * num_envs,
            "env_steps_per_s": n * num_envs / min(walls),
            "env_steps_per_cpu_s": n * num_envs / max(min(cpus), 1e-9),
        }
        if procs:
            out["worker_rss_mb"] = [rss_bytes(p.pid) / 2**20 for p in procs]
        return out
    finally:
        venv.close()


def workers(ids: list[str], steps: int, repeats: int) -> list[dict[str, Any]]:
    """Per id: 1 environment (sync) and 2 environments in 2 workers (async)."""
    rows = []
    for env_id in ids:
        one = vec_rate(env_id, 1, "sync", steps, repeats)
        two = vec_rate(env_id, 2, "async", steps, repeats)
        row = {
            "id": env_id,
            "sync_1_env_steps_per_s": one["env_steps_per_s"],
            "async_2_env_steps_per_s": two["env_steps_per_s"],
            "async_2_vs_sync_1": two["env_steps_per_s"] / one["env_steps_per_s"],
            "sync_1_env_steps_per_cpu_s": one["env_steps_per_cpu_s"],
            "async_2_env_steps_per_cpu_s": two["env_steps_per_cpu_s"],
            "worker_rss_mb": two.get("worker_rss_mb"),
        }
        rows.append(row)
        print(
            f"  {env_id:18s} 1 env {one['env_steps_per_s']:7.0f} /s, "
            f"2 workers {two['env_steps_per_s']:7.0f} /s",
            flush=True,
        )
    return rows


def parallel(env_id: str, counts: tuple[int, ...], steps: int, repeats: int) -> list[dict]:
    """Env steps/s against the number of environments, sync and async."""
    rows = []
    base = None
    for n in counts:
        for mode in ("sync", "async"):
            if mode == "async" and n == 1:
                continue  # one worker process only adds the pipe
            r = vec_rate(env_id, n, mode, steps, repeats)
            if n == 1:
                base = r["env_steps_per_s"]
            r["vs_1_env"] = None if base is None else r["env_steps_per_s"] / base
            rows.append(r)
            print(f"  {env_id} {mode:5s} x{n}: {r['env_steps_per_s']:7.0f} env steps/s", flush=True)
    return rows


def memory(env_id: str, count: int) -> dict[str, Any]:
    """RSS added per environment instance in this process, MB (mean over ``count``)."""
    gc.collect()
    env0 = gym.make(env_id)  # the first one also loads code, tables and shared caches
    env0.reset(seed=0)
    gc.collect()
    before = rss_bytes()
    envs = []
    for i in range(count):
        env = gym.make(env_id)
        env.reset(seed=i)
        envs.append(env)
    gc.collect()
    after = rss_bytes()
    u = envs[0].unwrapped
    sizes = {
        # MuJoCo's own buffers of one instance; the arena is reserved, and only the part a step
        # touches becomes resident, so it can exceed the RSS increase.
        "mjmodel_mb": u.model.nbuffer / 2**20,
        "mjdata_mb": u.data.nbuffer / 2**20,
        "mjdata_arena_mb": u.data.narena / 2**20,
    }
    for env in envs + [env0]:
        env.close()
    return {
        "id": env_id,
        "instances": count,
        "rss_per_env_mb": (after - before) / count / 2**20,
        "process_rss_mb": after / 2**20,
        **sizes,
    }


# --- driver -------------------------------------------------------------------------------------


def run(quick: bool = False, repeats: int | None = None) -> dict[str, Any]:
    """Every section; a dict for the JSON record."""
    reps = repeats if repeats is not None else (1 if quick else 3)
    ids = ["SECR-Bend-v0"] if quick else secr_env.env_ids()
    steps = 100 if quick else 1000
    out: dict[str, Any] = {"name": "scaling", "cpu_count": os.cpu_count(), "repeats": reps}
    print("  -- cost vs number of disks", flush=True)
    out["disks"] = disk_sweep(quick, 0.2 if quick else 1.0, reps)
    out["disks_sim_s"] = 0.2 if quick else 1.0
    print("  -- 1 and 2 workers", flush=True)
    out["workers"] = workers(ids, steps, reps)
    print("  -- parallel environments", flush=True)
    # Quick: the workers section already ran 1 (sync) and 2 (async) environments.
    out["parallel"] = parallel("SECR-Bend-v0", (2,) if quick else PARALLEL_ENVS, steps, reps)
    print("  -- memory", flush=True)
    out["memory"] = [memory(i, 2 if quick else 4) for i in ids]
    return out


def _f(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def tables(res: dict[str, Any]) -> dict[str, str]:
    """Markdown tables, one per section."""
    t: dict[str, str] = {}
    lines = [
        f"Bare model, first {res['disks_sim_s']:g} s of the curl, one thread.",
        "",
        "| variant | disks | k | notch deg | nv | length mm | tip radius mm | steps/s "
        "| x real time | vs 10 disks | steps/CPU-s | constraint rows | status |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in res["disks"]:
        length = r.get("length_m")
        lines.append(
            f"| {r['variant']} | {r['n_disks']} | {_f(r.get('k'), '.4f')} | "
            f"{_f(r.get('notch_deg'), '.1f')} | {_f(r.get('nv'), 'd')} | "
            f"{_f(None if length is None else 1e3 * length, '.0f')} | "
            f"{_f(r.get('tip_outer_radius_mm'), '.2f')} | {_f(r.get('steps_per_s'), ',.0f')} | "
            f"{_f(r.get('realtime_factor'), '.1f')} | {_f(r.get('vs_10_disks'), '.2f')} | "
            f"{_f(r.get('cpu_steps_per_s'), ',.0f')} | "
            f"{_f(r.get('mean_nefc'), '.0f')} | {r['status'].replace('|', '/')} |"
        )
    t["disks"] = "\n".join(lines)
    lines = [
        "| id | 1 env (sync) steps/s | 2 envs, 2 workers (async) steps/s | ratio "
        "| 1 env steps/CPU-s | 2 workers steps/CPU-s | worker RSS MB |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res["workers"]:
        rss = r.get("worker_rss_mb")
        lines.append(
            f"| {r['id']} | {r['sync_1_env_steps_per_s']:,.0f} | "
            f"{r['async_2_env_steps_per_s']:,.0f} | {r['async_2_vs_sync_1']:.2f} | "
            f"{_f(r.get('sync_1_env_steps_per_cpu_s'), ',.0f')} | "
            f"{_f(r.get('async_2_env_steps_per_cpu_s'), ',.0f')} | "
            f"{'-' if not rss else ', '.join(f'{x:.0f}' for x in rss)} |"
        )
    t["workers"] = "\n".join(lines)
    lines = [
        f"{res['cpu_count']} CPU cores.",
        "",
        "| id | mode | envs | env steps/s | vs 1 env | env steps/CPU-s |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in res["parallel"]:
        lines.append(
            f"| {r['id']} | {r['mode']} | {r['num_envs']} | {r['env_steps_per_s']:,.0f} | "
            f"{_f(r['vs_1_env'], '.2f')} | {_f(r.get('env_steps_per_cpu_s'), ',.0f')} |"
        )
    t["parallel"] = "\n".join(lines)
    lines = [
        "| id | instances | RSS per env MB | process RSS MB | MjModel MB | MjData MB "
        "| MjData arena (reserved) MB |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res["memory"]:
        lines.append(
            f"| {r['id']} | {r['instances']} | {r['rss_per_env_mb']:.2f} | "
            f"{r['process_rss_mb']:.0f} | {_f(r.get('mjmodel_mb'), '.2f')} | "
            f"{_f(r.get('mjdata_mb'), '.2f')} | {_f(r.get('mjdata_arena_mb'), '.0f')} |"
        )
    t["memory"] = "\n".join(lines)
    return t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--repeats", type=int, default=None)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    res = run(args.quick, args.repeats)
    for name, table in tables(res).items():
        print(f"\n## {name}\n\n{table}")
    if args.json:
        from secr_env._io import write_text_atomic

        write_text_atomic(args.json, json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
