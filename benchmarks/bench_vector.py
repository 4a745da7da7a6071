"""Environment steps per second against the number of worlds K, per vectorisation.

    PYTHONPATH=. python benchmarks/bench_vector.py [--env SECR-Grasp-v0] [--ks 1,2,4,8]
        [--modes single,sync,async,subproc,cpu,warp]
        [--steps 150] [--rounds 3]
        [--warp-device cuda:0] [--env-kwargs JSON] [--json FILE]

Modes: ``single`` one process, one env (the baseline, K ignored); ``sync`` gymnasium
SyncVectorEnv; ``async`` gymnasium AsyncVectorEnv (one process per env); ``subproc``
stable-baselines3 SubprocVecEnv (forkserver); ``cpu`` BatchedVectorEnv on mujoco.batch with all
cores; ``warp`` BatchedVectorEnv on MuJoCo Warp (``--warp-device``, default ``cuda:0`` when Warp
sees a GPU, else skipped unless ``--warp-device cpu``). Both batched backends run the task's
array code over all worlds at once.

Each measurement steps ``--steps`` vector steps of uniform random actions (autoresets included)
after a warm-up, takes the best of ``--rounds`` rounds, and reports ``K * steps / seconds``. The
load average is printed with the results: on a shared machine read them relative to each other.

On a GPU machine (``pip install -e ".[warp]"``, CUDA driver present)::

    PYTHONPATH=. python benchmarks/bench_vector.py --env SECR-Grasp-v0 \\
        --env-kwargs '{"multiccd": false}' --modes single,cpu,warp \\
        --ks 64,256,1024,4096 --warp-device cuda:0 --host-accounting 1024

``--host-accounting K`` splits the CPU time of a batched step of K worlds into the physics call
(``mujoco.batch`` or the Warp kernels) and the host's rest, per backend.
``--physics-scaling K`` times ``mujoco.batch`` alone for K worlds on one thread and on all
cores (the ceiling of any env step that runs the physics through it).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from typing import Any

import numpy as np

from secr_env._io import write_text_atomic


def _make(mode: str, env_id: str, k: int, kwargs: dict[str, Any], warp_device: str | None):
    import gymnasium as gym

    import secr_env  # noqa: F401
    from secr_env.vector import BatchedVectorEnv

    qualified = f"secr_env:{env_id}"
    if mode == "single":
        return gym.make(env_id, **kwargs)
    if mode == "sync":
        return gym.vector.SyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in range(k)])
    if mode == "async":
        return gym.vector.AsyncVectorEnv(
            [lambda: gym.make(qualified, **kwargs) for _ in range(k)], context="forkserver"
        )
    if mode == "subproc":
        from stable_baselines3.common.vec_env import SubprocVecEnv

        return SubprocVecEnv(
            [lambda: gym.make(qualified, **kwargs) for _ in range(k)], start_method="forkserver"
        )
    if mode in ("cpu", "warp"):
        options = {"device": warp_device} if mode == "warp" else None
        return BatchedVectorEnv(env_id, k, backend=mode, backend_options=options, **kwargs)
    raise ValueError(f"invalid mode={mode!r}")


def _time_steps(env: Any, mode: str, k: int, steps: int, rounds: int) -> float:
    """Best steps/s (env steps, all worlds) over ``rounds`` rounds of ``steps`` steps."""
    rng = np.random.default_rng(0)
    n = 1 if mode == "single" else k
    acts = rng.uniform(-1, 1, (steps, n, 3)).astype(np.float32)
    if mode == "subproc":
        env.seed(0)
        env.reset()

        def step(a):
            env.step(a)
    elif mode == "single":
        env.reset(seed=0)

        def step(a):
            _, _, term, trunc, _ = env.step(a[0])
            if term or trunc:
                env.reset()
    else:
        env.reset(seed=0)

        def step(a):
            env.step(a)

    for a in acts[:5]:  # warm-up (kernel compilation, caches, worker start)
        step(a)
    best = 0.0
    for _ in range(rounds):
        t0 = time.perf_counter()
        for a in acts:
            step(a)
        best = max(best, n * steps / (time.perf_counter() - t0))
    return best


def cpu_accounting(env_id: str, k: int, steps: int, kwargs: dict[str, Any]) -> dict[str, float]:
    """CPU seconds per env step (``time.thread_time``, which a busy machine barely inflates).

    Times one env and a one-thread ``cpu`` batch, split into the batched physics call and the
    rest (Python task code, copies), and estimates the batch on n free cores as
    ``rest + physics / n``: an estimate, for machines too loaded to measure wall-clock scaling.
    """
    import gymnasium as gym

    import secr_env  # noqa: F401
    from secr_env.vector import BatchedVectorEnv

    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (steps, k, 3)).astype(np.float32)
    single = gym.make(env_id, **kwargs)
    single.reset(seed=0)
    t0 = time.thread_time()
    for a in acts:
        for row in a:
            _, _, term, trunc, _ = single.step(row)
            if term or trunc:
                single.reset()
    single_s = (time.thread_time() - t0) / (steps * k)
    single.close()
    vec = BatchedVectorEnv(env_id, k, backend="cpu", backend_options={"nthread": 1}, **kwargs)
    vec.reset(seed=0)
    phys, rest = _physics_and_rest(vec, acts, "step")
    return {
        "single_cpu_s_per_step": single_s,
        "batch_physics_cpu_s_per_step": phys,
        "batch_rest_cpu_s_per_step": rest,
        "estimated_speedup_2_cores": single_s / (rest + phys / 2),
    }


def _physics_and_rest(
    vec: Any, acts: np.ndarray, method: str, clock: Any = time.thread_time
) -> tuple[float, float]:
    """Step ``vec`` through ``acts`` (steps, K, 3), then close it; seconds of ``clock`` per
    world step inside the backend's ``method`` (the physics) and outside it (the rest).
    The default, ``time.thread_time``, is CPU time, which a busy machine barely inflates."""
    inner = [0.0]
    raw = getattr(vec.backend, method)

    def timed(*args: Any) -> Any:
        t = clock()
        try:
            return raw(*args)
        finally:
            inner[0] += clock() - t

    setattr(vec.backend, method, timed)
    t0 = clock()
    for a in acts:
        vec.step(a)
    n = acts.shape[0] * acts.shape[1]
    total = (clock() - t0) / n
    vec.close()
    return inner[0] / n, total - inner[0] / n


def physics_scaling(
    env_id: str, k: int, steps: int, kwargs: dict[str, Any], rounds: int = 3
) -> dict[str, float]:
    """How ``mujoco.batch`` alone scales from one thread to all cores.

    ``rounds`` alternating pairs of batched envs of ``k`` worlds, on 1 and on
    ``os.cpu_count()`` threads, step the same ``steps`` random actions; the wall time inside
    the backend's step gives world steps per second. Returns the best rate of each and their
    ratio. Wall time, not CPU time: the physics runs on the
    pool's threads.
    """
    import secr_env  # noqa: F401
    from secr_env.vector import BatchedVectorEnv

    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (steps, k, 3)).astype(np.float32)
    threads = {"one": 1, "all": os.cpu_count() or 1}
    best = dict.fromkeys(threads, 0.0)
    for _ in range(rounds):
        for key, n in threads.items():
            options = {"nthread": n}
            vec = BatchedVectorEnv(env_id, k, backend_options=options, **kwargs)
            vec.reset(seed=0)
            phys, _ = _physics_and_rest(vec, acts, "step", clock=time.perf_counter)
            best[key] = max(best[key], 1.0 / phys)
    return {
        "one_thread_world_steps_per_s": best["one"],
        "all_threads_world_steps_per_s": best["all"],
        "threads": float(threads["all"]),
        "scaling": best["all"] / best["one"],
    }


def host_accounting(
    env_id: str,
    k: int,
    steps: int,
    kwargs: dict[str, Any],
    backend: str,
    warp_device: str | None = None,
) -> dict[str, float]:
    """CPU seconds per world step of a batched env, split into physics and the host's rest.

    Physics is the backend's step on one thread (``cpu``: ``mujoco.batch`` and reading each
    world's state into it) or the Warp kernels (``warp``,
    ``mujoco_warp.step`` calls; on a GPU they only launch and the wait is outside them, so
    the split is meaningful on Warp's CPU device). The rest is everything else a vector step
    does on the host: set-points, copies, the task code, ``info``, autoresets. Times are
    ``time.thread_time``, which a busy machine barely inflates.
    """
    import secr_env  # noqa: F401
    from secr_env.vector import BatchedVectorEnv

    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (steps, k, 3)).astype(np.float32)
    options: dict[str, Any] = {"nthread": 1} if backend == "cpu" else {"device": warp_device}
    vec = BatchedVectorEnv(env_id, k, backend=backend, backend_options=options, **kwargs)
    vec.reset(seed=0)
    for a in acts[:3]:  # warm-up: Warp kernel loading, first uploads
        vec.step(a)
    # cpu: the backend's step (mujoco.batch, and its per-world state reads); warp: the kernels.
    phys, rest = _physics_and_rest(vec, acts, "_substeps" if backend == "warp" else "step")
    return {"physics_cpu_s_per_step": phys, "rest_cpu_s_per_step": rest}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env", default="SECR-Grasp-v0")
    p.add_argument("--ks", default="1,2,4,8", help="comma-separated numbers of worlds")
    p.add_argument("--modes", default="single,sync,async,subproc,cpu,warp")
    p.add_argument(
        "--host-accounting",
        type=int,
        default=0,
        metavar="K",
        help="also split a batched step's CPU time for K worlds per backend",
    )
    p.add_argument("--steps", type=int, default=150, help="vector steps per round")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--warp-device", default=None, help="cuda:0, cpu; default: cuda:0 if any")
    p.add_argument("--env-kwargs", default="{}", help="JSON keyword arguments of gym.make")
    p.add_argument("--json", default=None, help="write the results here")
    p.add_argument(
        "--cpu-accounting",
        type=int,
        default=0,
        metavar="K",
        help="also split CPU time per step for K worlds (see cpu_accounting)",
    )
    p.add_argument(
        "--physics-scaling",
        type=int,
        default=0,
        metavar="K",
        help="also time mujoco.batch alone for K worlds on 1 thread and on all cores",
    )
    args = p.parse_args(argv)
    ks = [int(x) for x in args.ks.split(",")]
    modes = args.modes.split(",")
    kwargs = json.loads(args.env_kwargs)
    warp_device = args.warp_device
    if any(m.startswith("warp") for m in modes) and warp_device is None:
        try:
            import warp as wp

            warp_device = "cuda:0" if wp.get_cuda_device_count() > 0 else None
        except ImportError:
            warp_device = None
        if warp_device is None:
            print("warp: no CUDA device (pass --warp-device cpu to time Warp's CPU device)")
            modes = [m for m in modes if not m.startswith("warp")]
    import mujoco

    results: dict[str, Any] = {
        "env": args.env,
        "env_kwargs": kwargs,
        "cpu_count": os.cpu_count(),
        "machine": platform.processor() or platform.machine(),
        "mujoco": mujoco.__version__,
        "load_before": os.getloadavg(),
        "steps_per_s": {},
    }
    print(f"{args.env}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}")
    print(f"{'mode':>12} " + " ".join(f"{'K=' + str(k):>10}" for k in ks))
    for mode in modes:
        row: dict[str, float | str] = {}
        for k in [1] if mode == "single" else ks:
            try:
                env = _make(mode, args.env, k, kwargs, warp_device)
            except (NotImplementedError, ImportError, ValueError) as exc:
                row[str(k)] = f"error: {exc}"
                continue
            try:
                row[str(k)] = _time_steps(env, mode, k, args.steps, args.rounds)
            finally:
                env.close()
        results["steps_per_s"][mode] = row
        cells = [row.get(str(k), row.get("1") if mode == "single" else "") for k in ks]
        print(
            f"{mode:>12} "
            + " ".join(f"{c:>10.0f}" if isinstance(c, float) else f"{'-':>10}" for c in cells),
            flush=True,
        )
        for k, v in row.items():
            if isinstance(v, str):
                print(f"  {mode} K={k}: {v}")
    if args.cpu_accounting:
        acc = cpu_accounting(args.env, args.cpu_accounting, args.steps, kwargs)
        results["cpu_accounting"] = {"k": args.cpu_accounting, **acc}
        print(
            f"CPU time per env step, K={args.cpu_accounting}: single env "
            f"{acc['single_cpu_s_per_step'] * 1e6:.0f} us; batch physics "
            f"{acc['batch_physics_cpu_s_per_step'] * 1e6:.0f} us + rest "
            f"{acc['batch_rest_cpu_s_per_step'] * 1e6:.0f} us; estimated cpu-backend speed-up "
            f"on 2 free cores {acc['estimated_speedup_2_cores']:.2f}x"
        )
    if args.host_accounting:
        k = args.host_accounting
        acc_rows: dict[str, dict[str, float]] = {}
        backends = ["cpu"] + (["warp"] if warp_device is not None else [])
        for backend in backends:
            try:
                row = host_accounting(args.env, k, args.steps, kwargs, backend, warp_device)
            except NotImplementedError as exc:
                print(f"  host accounting {backend}: {exc}")
                continue
            acc_rows[backend] = row
            print(
                f"CPU time per world step, K={k}, {backend}: physics "
                f"{row['physics_cpu_s_per_step'] * 1e6:.1f} us, host rest "
                f"{row['rest_cpu_s_per_step'] * 1e6:.1f} us",
                flush=True,
            )
        results["host_accounting"] = {"k": k, **acc_rows}
    if args.physics_scaling:
        k = args.physics_scaling
        sc = physics_scaling(args.env, k, args.steps, kwargs, rounds=args.rounds)
        results["physics_scaling"] = {"k": k, **sc}
        print(
            f"mujoco.batch alone, K={k}: {sc['one_thread_world_steps_per_s']:.0f} world steps/s "
            f"on 1 thread, {sc['all_threads_world_steps_per_s']:.0f} on "
            f"{sc['threads']:.0f}: {sc['scaling']:.2f}x",
            flush=True,
        )
    results["load_after"] = os.getloadavg()
    print(f"load average after: {results['load_after'][0]:.2f}")
    if args.json:
        write_text_atomic(args.json, json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
