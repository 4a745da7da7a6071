"""The one episode loop: run any :class:`~secr_env.policies.Policy` in an environment.

:func:`run_episode` is what the demo, the evaluation, the scripted demonstrations of the warm
start and the policy comparison run; they differ only in the policy they pass and in what they
do after each step (``on_step``: record a transition, write a video frame, advance a progress
bar). :func:`make_env` and :func:`check_video_backend` are the checks those callers make before
an episode starts; :func:`video_writer` writes the frames.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from secr_env._checks import check_int
from secr_env._io import atomic_path
from secr_env.policies.base import Policy


@dataclass(frozen=True)
class Transition:
    """One control step, as passed to ``on_step``.

    Attributes:
        index: step number in the episode, from 0.
        obs: the observation the action was chosen from.
        info: the ``info`` that came with ``obs`` (from the reset or the previous step).
        action: the action passed to ``env.step`` (float32, shape (3,)).
        reward: the step's reward.
        next_obs: the observation after the step.
        next_info: the ``info`` after the step.
        terminated, truncated: the step's episode-end flags.
    """

    index: int
    obs: np.ndarray
    info: Mapping[str, Any]
    action: np.ndarray
    reward: float
    next_obs: np.ndarray
    next_info: Mapping[str, Any]
    terminated: bool
    truncated: bool


@dataclass(frozen=True)
class EpisodeResult:
    """The outcome of :func:`run_episode`.

    Attributes:
        episode_return: sum of the rewards (undiscounted).
        length: control steps taken.
        success: the last ``info["is_success"]`` (False when the env reports none).
        terminated, truncated: the last step's flags (both False when ``max_steps`` ended the
            episode first, or no step was taken).
        info: the last ``info`` (the reset's when no step was taken).
        reset_info: the ``info`` returned by ``env.reset``.
    """

    episode_return: float
    length: int
    success: bool
    terminated: bool
    truncated: bool
    info: dict[str, Any]
    reset_info: dict[str, Any]


def run_episode(
    env: gym.Env,
    policy: Policy,
    *,
    seed: int | None = None,
    options: dict[str, Any] | None = None,
    on_step: Callable[[Transition], None] | None = None,
    max_steps: int | None = None,
) -> EpisodeResult:
    """Reset ``env`` (with ``seed`` and ``options``), call ``policy.reset()``, then step with
    ``policy.act(obs, info)`` until the episode terminates or is truncated, or ``max_steps``
    steps (if given) were taken.

    ``on_step`` is called after every step with its :class:`Transition` (e.g. to append
    ``env.render()`` to a video). The loop adds no randomness: the same seed, policy state and
    environment give the same trajectory.
    """
    if max_steps is not None:
        check_int("max_steps", max_steps, 0)
    obs, info = env.reset(seed=seed, options=options)
    reset_info = info
    policy.reset()
    ret, length = 0.0, 0
    terminated = truncated = False
    while max_steps is None or length < max_steps:
        action = policy.act(obs, info)
        next_obs, reward, terminated, truncated, next_info = env.step(action)
        ret += float(reward)
        if on_step is not None:
            on_step(
                Transition(
                    length,
                    obs,
                    info,
                    action,
                    float(reward),
                    next_obs,
                    next_info,
                    bool(terminated),
                    bool(truncated),
                )
            )
        obs, info = next_obs, next_info
        length += 1
        if terminated or truncated:
            break
    return EpisodeResult(
        episode_return=ret,
        length=length,
        success=bool(info.get("is_success", False)),
        terminated=bool(terminated),
        truncated=bool(truncated),
        info=info,
        reset_info=reset_info,
    )


def make_env(env_id: str, **kwargs: Any) -> gym.Env:
    """``gym.make(env_id, **kwargs)`` with a ValueError for an unknown id or keyword argument
    (gymnasium raises its own error types, which the command line does not report as user
    errors)."""
    import secr_env  # noqa: F401 - registers the ids

    try:
        return gym.make(env_id, **kwargs)
    except gym.error.Error as exc:
        raise ValueError(
            f"invalid env={env_id!r}: allowed a registered env id, e.g. one of "
            f"{list(secr_env.env_ids())} ({exc})"
        ) from None
    except TypeError as exc:
        raise ValueError(f"invalid env_kwargs for {env_id}: {exc}") from None


_HEADLESS_GL = ("egl", "osmesa")
_NO_GL = ("disable", "disabled", "off", "false", "0")


def check_video_backend(video: str | os.PathLike[str] | None) -> None:
    """ValueError if a ``video`` is asked for and MuJoCo cannot render in this process.

    MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when it is first imported (before any
    secr-env code runs), so the variable must be set in the environment of the process: without
    a display (Linux, no ``DISPLAY`` or ``WAYLAND_DISPLAY``) it must be ``egl`` or ``osmesa``.
    """
    if video is None:
        return
    gl = os.environ.get("MUJOCO_GL", "").strip().lower()
    if gl in _HEADLESS_GL:
        return
    hint = "set MUJOCO_GL=egl (or osmesa) before Python starts, e.g. MUJOCO_GL=egl secr-env ..."
    if gl in _NO_GL:
        raise ValueError(f"invalid video={str(video)!r}: rendering is off (MUJOCO_GL={gl}); {hint}")
    headless = not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if sys.platform.startswith("linux") and headless:
        raise ValueError(f"invalid video={str(video)!r}: no display to render on; {hint}")


@contextlib.contextmanager
def video_writer(path: str | os.PathLike[str], fps: int) -> Iterator[Any]:
    """An imageio MP4 writer (H.264, ``fps`` frames per second; ``append_data(frame)`` takes an
    RGB uint8 array (H, W, 3)) onto a temporary file, renamed over ``path`` on success.

    ImportError without imageio (``pip install 'secr-env[video]'``).
    """
    try:
        import imageio.v2 as imageio
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise ImportError("video output needs imageio: pip install 'secr-env[video]'") from exc
    with atomic_path(Path(path)) as tmp:
        writer = imageio.get_writer(
            str(tmp), format="FFMPEG", fps=fps, codec="libx264", macro_block_size=16
        )
        try:
            yield writer
        finally:
            writer.close()
