"""Demonstration episodes: run a scripted or the shipped trained policy, record a video,
report metrics."""

from __future__ import annotations

import contextlib
import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import gymnasium as gym
import numpy as np

from secr_env._checks import check_int
from secr_env._io import check_output_path, write_text_atomic
from secr_env.envs.registration import env_id
from secr_env.policies.base import Policy
from secr_env.policies.rollout import (
    Transition,
    check_video_backend,
    make_env,
    run_episode,
    video_writer,
)
from secr_env.policies.scripted import (
    ContractBendPolicy,
    CurlPolicy,
    GraspPolicy,
    ScriptedPolicy,
    UncurlPolicy,
)

if TYPE_CHECKING:
    from secr_env.envs.base import RollingDiskEnv

DEMOS = ("curl", "uncurl", "contract-bend", "grasp")
POLICY_KINDS = ("scripted", "trained")
# (environment task, episode steps at 50 Hz)
_DEMO_ENV = {
    "curl": ("Bend", 150),
    "uncurl": ("Bend", 200),
    "contract-bend": ("Contract", 200),
    "grasp": ("Grasp", 250),
}
DEMO_VARIANTS = ("secr", "ccecr")


def demo_env_id(demo: str, variant: str) -> str:
    """The env id a demo runs in, e.g. ``SECR-Grasp-v0``; ValueError for a bad name."""
    if demo not in DEMOS:
        raise ValueError(f"invalid demo={demo!r}: allowed {list(DEMOS)}")
    if variant not in DEMO_VARIANTS:
        raise ValueError(f"invalid variant={variant!r}: allowed {sorted(DEMO_VARIANTS)}")
    return env_id(variant, _DEMO_ENV[demo][0])


def make_demo(
    demo: str,
    variant: str,
    obj: str = "cylinder",
    render: bool = False,
    width: int = 480,
    height: int = 480,
    camera: str = "side_view",
    env_kwargs: dict[str, Any] | None = None,
) -> tuple[gym.Env, ScriptedPolicy, int]:
    """Environment, scripted policy and episode length (steps) of a demo; ``env_kwargs`` are
    passed on to ``gym.make`` (e.g. the observation mode a trained policy needs)."""
    env_id = demo_env_id(demo, variant)
    steps = _DEMO_ENV[demo][1]
    kwargs: dict[str, Any] = {"max_episode_steps": steps, **(env_kwargs or {})}
    if render:
        kwargs.update(render_mode="rgb_array", width=width, height=height, camera_name=camera)
    if demo == "grasp":
        kwargs["object"] = obj
    env = make_env(env_id, **kwargs)
    if demo == "grasp":
        release_s = float(cast("Any", env.unwrapped).grasp_time_s)
        policy: ScriptedPolicy = GraspPolicy.for_object(obj, variant, release_s)
    elif demo == "curl":
        policy = CurlPolicy()
    elif demo == "uncurl":
        policy = UncurlPolicy()
    else:
        policy = ContractBendPolicy()
    return env, policy, steps


def _success(demo: str, env: gym.Env, info: dict[str, Any], total_bend_deg: float) -> bool:
    p = cast("RollingDiskEnv", env.unwrapped).params
    if demo == "grasp":
        return bool(info["is_success"])
    if demo == "curl":
        return total_bend_deg >= (360.0 if p.family == "secr" else 180.0)
    if demo == "uncurl":
        return total_bend_deg < 10.0
    shortening = p.length_m() - info["length"]
    return (
        shortening > 0.5 * float(np.sum(p.max_contraction_m()[: p.contraction_end_disk()]))
        and total_bend_deg > 90.0
    )


def run_demo(
    demo: str,
    variant: str = "secr",
    obj: str = "cylinder",
    seed: int = 0,
    video: str | Path | None = None,
    json_path: str | Path | None = None,
    width: int = 480,
    height: int = 480,
    camera: str = "side_view",
    progress: bool = True,
    policy: str = "scripted",
) -> dict[str, Any]:
    """Run one episode; optionally write an MP4 and a JSON of the metrics.

    ``policy``: ``"scripted"`` (open-loop command profile) or ``"trained"`` (the policy shipped
    with the package for the demo's env id, see :mod:`secr_env.policies.trained`; the SECR
    and CCECR grasps have one). Both run in :func:`secr_env.policies.run_episode`. ``video`` needs
    imageio and, without a display, ``MUJOCO_GL=egl`` (checked before the episode starts).
    Returns the metrics: success, final length (m), tip position (m), robot-object contacts,
    total bend (deg), simulated and wall time (s), steps and frames written.
    """
    if policy not in POLICY_KINDS:
        raise ValueError(f"invalid policy={policy!r}: allowed {list(POLICY_KINDS)}")
    env_id = demo_env_id(demo, variant)
    if json_path is not None:
        check_output_path(json_path, "json_path")
    if video is not None:
        check_output_path(video, "video")
        check_int("width", width, 1)
        check_int("height", height, 1)
        check_video_backend(video)
    actor = None
    if policy == "trained":
        from secr_env.policies.trained import load_shipped

        actor = load_shipped(env_id)
    env, script, steps = make_demo(
        demo,
        variant,
        obj,
        render=video is not None,
        width=width,
        height=height,
        camera=camera,
        env_kwargs=actor.metadata.get("env_kwargs") if actor is not None else None,
    )
    runner: Policy = actor if actor is not None else script
    u = cast("RollingDiskEnv", env.unwrapped)
    t0 = time.perf_counter()
    with contextlib.ExitStack() as stack:
        stack.callback(env.close)
        with contextlib.ExitStack() as recording:
            writer = (
                recording.enter_context(video_writer(video, u.metadata["render_fps"]))
                if video
                else None
            )
            bar = recording.enter_context(_progress(steps, f"{demo} ({variant})", enabled=progress))

            def on_step(_: Transition) -> None:
                if writer is not None:
                    writer.append_data(env.render())
                bar.update(1)

            result = run_episode(env, runner, seed=seed, on_step=on_step, max_steps=steps)
        info = result.info
        total_bend = float(np.degrees(np.abs(u.idx.rolling_angles(u.data).sum(axis=0)).max()))
        metrics = {
            "demo": demo,
            "variant": variant,
            "object": obj if demo == "grasp" else None,
            "policy": policy,
            "seed": seed,
            "success": _success(demo, env, info, total_bend),
            "final_length_m": float(info["length"]),
            "tip_pos_m": [float(x) for x in info["tip_pos"]],
            "total_bend_deg": total_bend,
            "contacts": int(info.get("contacts", u.data.ncon)),
            "sim_time_s": float(u.data.time),
            "steps": int(round(u.data.time / u.sim.control_dt)),
            "sim_unstable": bool(info["sim_unstable"]),
            "wall_time_s": time.perf_counter() - t0,
            "video": str(video) if video else None,
            "frames": result.length if writer is not None else 0,
        }
    if json_path:
        write_text_atomic(json_path, json.dumps(metrics, indent=2) + "\n")
    return metrics


@contextlib.contextmanager
def _progress(total: int, desc: str, enabled: bool) -> Iterator[Any]:
    """A tqdm progress bar (a silent stand-in when disabled or tqdm is missing)."""
    if enabled:
        try:
            from tqdm import tqdm
        except ImportError:  # pragma: no cover
            tqdm = None
        if tqdm is not None:
            with tqdm(total=total, desc=desc, unit="step", leave=False) as bar:
                yield bar
            return

    class _Null:
        def update(self, n: int) -> None: ...

    yield _Null()
