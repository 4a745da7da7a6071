"""Env steps/s of this checkout against another git ref, side by side, as ratios.

    PYTHONPATH=. python benchmarks/compare_ref.py --ref REF [--ids ID ...] [--ref-ids ID ...]
        [--load scripted|random] [--steps N] [--rounds R] [--vector-host K] [--json FILE]

The ref is checked out into a temporary ``git worktree``. Each round runs, for every id, one
child process per tree (this checkout, then the ref, alternating which goes first), which
steps ``gym.make(ID)`` for ``--steps`` control steps and reports the thread CPU time of the
stepping loop only (imports, model compilation and the first reset excluded). The load is the
closed-loop scripted grasp for grasp ids and seeded uniform random actions otherwise, with
resets inside the loop (``--load random``: random actions for every id, for refs without
the closed-loop grasp). The report takes the best round of each tree and prints
``steps/s (this)``, ``steps/s (ref)`` and their ratio, so a speed change is one number from
one run, not two numbers from two days.

``--ref-ids`` (one per ``--ids`` entry) times a different id in the ref, for instance this
checkout's fast model ``SECRPlanar-Grasp-v0`` against an older main's full ``SECR-Grasp-v0``.

``--physics`` reports the thread CPU time of MuJoCo's physics step (``mujoco.mj_step``, timed
call by call in the same loop) per physics step instead, and the ratio ref over this.
``--ref-jacobian auto|sparse|dense`` sets the ref's ``model.opt.jacobian`` after it is built
(for instance ``auto``, MuJoCo's default, to time a ref with the dense-Jacobian lever off).

``--vector-host K`` compares the batched vector env's host cost instead: each child steps a
``BatchedVectorEnv`` of K worlds (``cpu`` backend, one thread, seeded random actions) and
reports the thread CPU time outside the backend's physics call (set-points, state, the task
code, ``info``, autoresets) per world step; the ratio is the ref's time over this checkout's.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
from secr_env.cli import ArgumentParser  # noqa: E402

_CHILD = r"""
import json, sys, time
import mujoco
import numpy as np
import gymnasium as gym
import secr_env
env_id, steps, physics, jacobian = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4]
load = sys.argv[5]
inner = [0.0, 0]
if physics:
    raw_step = mujoco.mj_step
    def timed_step(*args):
        t = time.thread_time()
        raw_step(*args)
        inner[0] += time.thread_time() - t
        inner[1] += 1
    mujoco.mj_step = timed_step
env = gym.make(env_id)
if jacobian:
    env.unwrapped.model.opt.jacobian = int(getattr(mujoco.mjtJacobian, "mjJAC_" + jacobian.upper()))
obs, info = env.reset(seed=1000)
inner[:] = [0.0, 0]
if "Grasp" in env_id and load == "scripted":
    from secr_env.policies import ClosedLoopGraspPolicy
    policy = ClosedLoopGraspPolicy.for_env(env)
    act = lambda obs, info: policy.act(obs, info)
else:
    rng = np.random.default_rng(0)
    act = lambda obs, info: rng.uniform(-1.0, 1.0, 3).astype(np.float32)
seed = 1000
t0 = time.thread_time()
for _ in range(steps):
    obs, _, term, trunc, info = env.step(act(obs, info))
    if term or trunc:
        seed += 1
        obs, info = env.reset(seed=seed)
cpu_s = time.thread_time() - t0
print(json.dumps({
    "cpu_s": inner[0] / inner[1] if physics else cpu_s,
    "jacobian": mujoco.mjtJacobian(env.unwrapped.model.opt.jacobian).name,
}))
"""


_VECTOR_CHILD = r"""
import json, sys, time
import numpy as np
import secr_env
from secr_env.vector import BatchedVectorEnv
env_id, steps, k = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
vec = BatchedVectorEnv(env_id, k, backend="cpu", backend_options={"nthread": 1})
vec.reset(seed=1000)
acts = np.random.default_rng(0).uniform(-1.0, 1.0, (steps + 3, k, 3)).astype(np.float32)
for a in acts[:3]:
    vec.step(a)
inner = [0.0]
raw = vec.backend.step
def timed(*args):
    t = time.thread_time()
    try:
        return raw(*args)
    finally:
        inner[0] += time.thread_time() - t
vec.backend.step = timed
t0 = time.thread_time()
for a in acts[3:]:
    vec.step(a)
total = time.thread_time() - t0
print(json.dumps({"cpu_s": (total - inner[0]) / (steps * k)}))
"""


JACOBIANS = ("auto", "sparse", "dense")
LOADS = ("scripted", "random")


def _run(
    tree: Path,
    env_id: str,
    steps: int,
    vector_k: int = 0,
    physics: bool = False,
    jacobian: str = "",
    load: str = "scripted",
) -> dict[str, Any]:
    """``cpu_s``: CPU seconds of the child's loop (``vector_k`` 0), seconds per physics step
    (``physics``) or host seconds per world step (``vector_k`` > 0). ``jacobian``: "" (the
    model's own) or one of :data:`JACOBIANS`, set on the model after it is built; the single
    env's child also reports its model's Jacobian option (``jacobian``, e.g. "mjJAC_AUTO")."""
    env = dict(os.environ, PYTHONPATH=str(tree), OMP_NUM_THREADS="1")
    child = (
        [_VECTOR_CHILD, env_id, str(steps), str(vector_k)]
        if vector_k
        else [_CHILD, env_id, str(steps), str(int(physics)), jacobian, load]
    )
    out = subprocess.run(
        [sys.executable, "-c", *child],
        capture_output=True,
        text=True,
        env=env,
        cwd=tree,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def check_ref_ids(ids: list[str], ref_ids: list[str] | None) -> list[str]:
    """The ids the ref runs: ``ref_ids``, one per entry of ``ids`` (None: ``ids`` themselves).

    Raises:
        ValueError: ``ref_ids`` of another length than ``ids``.
    """
    if ref_ids is None:
        return list(ids)
    if len(ref_ids) != len(ids):
        raise ValueError(
            f"invalid ref_ids of length {len(ref_ids)}: allowed one per id ({len(ids)})"
        )
    return list(ref_ids)


def _time_unit(physics: bool, vector_k: int) -> str:
    """The row key's unit of a mode that reports a time ("" for env steps/s)."""
    if physics:
        return "s_per_physics_step"
    return "host_s_per_world_step" if vector_k else ""


def compare(
    ref: str,
    ids: list[str],
    steps: int,
    rounds: int,
    vector_k: int = 0,
    physics: bool = False,
    ref_jacobian: str = "",
    ref_ids: list[str] | None = None,
    load: str = "scripted",
) -> dict[str, Any]:
    """Best-of-``rounds`` steps/s of each id in this checkout and in ``ref`` (``vector_k`` 0),
    the seconds per physics step (``physics``), or the batched vector env's host seconds per
    world step at K = ``vector_k``. ``ref_jacobian`` ("" or one of :data:`JACOBIANS`) sets the
    ref's Jacobian (not with ``vector_k``). ``ref_ids`` (None: ``ids``) are the ids the ref
    runs, one per entry of ``ids``; ``load`` (one of :data:`LOADS`) is the single env's load:
    the closed-loop scripted grasp on grasp ids, or random actions for every id."""
    ref_ids = check_ref_ids(ids, ref_ids)
    if load not in LOADS:
        raise ValueError(f"invalid load={load!r}: allowed one of {LOADS}")
    if ref_jacobian and (ref_jacobian not in JACOBIANS or vector_k):
        raise ValueError(
            f"invalid ref_jacobian={ref_jacobian!r}: allowed one of {JACOBIANS}, without vector_k"
        )
    if physics and vector_k:
        raise ValueError("invalid physics=True with vector_k > 0: choose one mode")
    with tempfile.TemporaryDirectory(prefix="secr_ref_") as tmp:
        wt = Path(tmp) / "ref"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), ref],
            check=True,
            capture_output=True,
        )
        try:
            commit = subprocess.run(
                ["git", "-C", str(wt), "rev-parse", "HEAD"],
                check=True,
                capture_output=True,
                text=True,
            ).stdout.strip()
            best: dict[str, dict[str, float]] = {i: {"this": 1e9, "ref": 1e9} for i in ids}
            jacobians: dict[str, dict[str, str]] = {i: {} for i in ids}
            for r in range(rounds):
                for env_id, ref_id in zip(ids, ref_ids, strict=True):
                    order = [("this", ROOT, "", env_id), ("ref", wt, ref_jacobian, ref_id)]
                    for name, tree, jac, run_id in order if r % 2 == 0 else order[::-1]:
                        out = _run(tree, run_id, steps, vector_k, physics, jac, load)
                        best[env_id][name] = min(best[env_id][name], float(out["cpu_s"]))
                        if "jacobian" in out:
                            jacobians[env_id][name] = out["jacobian"]
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)],
                check=False,
                capture_output=True,
            )
    rows: dict[str, dict[str, Any]] = {}
    unit = _time_unit(physics, vector_k)
    for env_id, b in best.items():
        if unit:  # times: the ratio is ref over this
            rows[env_id] = {f"this_{unit}": b["this"], f"ref_{unit}": b["ref"]}
            rows[env_id]["ratio"] = b["ref"] / b["this"]
        else:
            this, other = steps / b["this"], steps / b["ref"]
            rows[env_id] = {"this_steps_per_s": this, "ref_steps_per_s": other}
            rows[env_id]["ratio"] = this / other
        if not vector_k:  # the batched child does not report the Jacobian
            rows[env_id]["jacobians"] = jacobians[env_id]
    for env_id, ref_id in zip(ids, ref_ids, strict=True):
        rows[env_id]["ref_id"] = ref_id
    return {
        "ref": ref,
        "ref_commit": commit,
        "vector_k": vector_k,
        "physics": physics,
        "ref_jacobian": ref_jacobian or None,
        "load": load,
        "rows": rows,
    }


def main() -> None:
    ap = ArgumentParser(description=__doc__.split("\n\n")[0])  # errors: one line, exit 2
    ap.add_argument("--ref", required=True, help="git ref to compare against (e.g. a tag)")
    ap.add_argument("--ids", nargs="+", default=["SECR-Bend-v0", "SECR-Grasp-v0"])
    ap.add_argument(
        "--ref-ids",
        nargs="+",
        default=None,
        help="the ids the ref runs, one per --ids entry (default: the same ids)",
    )
    ap.add_argument(
        "--load",
        choices=LOADS,
        default="scripted",
        help="scripted: the closed-loop grasp on grasp ids, random actions otherwise; "
        "random: random actions on every id",
    )
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument(
        "--vector-host",
        type=int,
        default=0,
        metavar="K",
        help="compare the batched vector env's host time per world step at K worlds",
    )
    ap.add_argument(
        "--physics", action="store_true", help="compare the CPU time per physics step (mj_step)"
    )
    ap.add_argument(
        "--ref-jacobian",
        choices=JACOBIANS,
        default="",
        help="set the ref's model.opt.jacobian (e.g. auto: the dense-Jacobian lever off)",
    )
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if args.vector_host < 0:
        ap.error(f"invalid --vector-host {args.vector_host}: allowed K >= 1 (0: env steps/s)")
    try:
        check_ref_ids(args.ids, args.ref_ids)
    except ValueError as exc:
        ap.error(f"--ref-ids: {exc}")
    if args.vector_host and (args.physics or args.ref_jacobian):
        ap.error("--vector-host cannot be combined with --physics or --ref-jacobian")
    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    record = compare(
        args.ref,
        args.ids,
        args.steps,
        args.rounds,
        args.vector_host,
        args.physics,
        args.ref_jacobian,
        args.ref_ids,
        args.load,
    )
    sys.path.insert(0, str(HERE))
    from bench_model import environment  # the CPU model and the library versions

    record.update(
        this_commit=head,
        machine=environment(),
        steps=args.steps,
        rounds=args.rounds,
    )
    jac = f", ref jacobian {args.ref_jacobian}" if args.ref_jacobian else ""
    print(f"this {head[:9]} against {args.ref} ({record['ref_commit'][:9]}{jac})")
    if args.vector_host:
        print(f"host us per world step, K = {args.vector_host}")
    if args.physics:
        print("CPU us per physics step (mj_step); ratio ref / this")
    print(f"load: {args.load}")
    print(f"{'id':22s} {'ref id':22s} {'this':>9s} {'ref':>9s} {'ratio':>6s}")
    unit = _time_unit(args.physics, args.vector_host)
    for env_id, r in record["rows"].items():
        if unit:
            this_us, ref_us = r[f"this_{unit}"] * 1e6, r[f"ref_{unit}"] * 1e6
            print(f"{env_id:22s} {r['ref_id']:22s} {this_us:9.1f} {ref_us:9.1f} {r['ratio']:6.2f}")
            continue
        print(
            f"{env_id:22s} {r['ref_id']:22s} {r['this_steps_per_s']:9.0f} "
            f"{r['ref_steps_per_s']:9.0f} {r['ratio']:6.2f}"
        )
    if args.json:
        from secr_env._io import write_text_atomic

        write_text_atomic(args.json, json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
