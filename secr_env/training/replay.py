"""An off-policy run's replay buffer as a NumPy ``.npz`` (no pickle), so that a resumed SAC or
TD3 run continues with the transitions it had collected.

stable-baselines3's own ``save_replay_buffer`` pickles the buffer; a file from elsewhere must
never be unpickled unasked, so the run directory holds ``replay_buffer.npz`` instead: the filled
rows of the buffer's arrays, its write position, and the model's step count when it was saved
(a resume uses it only when that count is the checkpoint's). One file per run, replaced at each
checkpoint, at an interruption and at the end. Its size is about ``steps * n_envs *
(2 * obs_dim + act_dim + 3) * 4`` bytes (float32 observations) while the buffer fills.
"""

from __future__ import annotations

import contextlib
import os
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from secr_env._io import atomic_path

#: File name of a run's replay buffer, in the run directory.
REPLAY_BUFFER_FILE = "replay_buffer.npz"

_ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")


def save_replay_buffer(buffer: Any, path: str | os.PathLike[str], num_timesteps: int) -> Path:
    """Write ``buffer`` (a stable-baselines3 ``ReplayBuffer``) to ``path`` (``.npz``,
    atomically), stamped with the model's step count ``num_timesteps``."""
    path = Path(path)
    if path.suffix != ".npz":
        raise ValueError(f"invalid path={str(path)!r}: allowed a path ending in .npz")
    filled = buffer.buffer_size if buffer.full else buffer.pos
    fields: dict[str, Any] = {
        name: np.asarray(getattr(buffer, name))[:filled]
        for name in _ARRAYS
        if getattr(buffer, name, None) is not None
    }
    fields.update(
        pos=np.int64(buffer.pos),
        full=np.bool_(buffer.full),
        buffer_size=np.int64(buffer.buffer_size),
        num_timesteps=np.int64(num_timesteps),
    )
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(f, **fields)
    return path


@contextlib.contextmanager
def _opened(path: str | os.PathLike[str]) -> Iterator[Any]:
    """``np.load(path)`` without pickles; a file that cannot be read as one (or lacks a key
    read inside the block) is a ValueError naming it."""
    try:
        with np.load(path, allow_pickle=False) as z:
            yield z
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise ValueError(
            f"{path} is not a valid replay buffer file: {type(exc).__name__}: {exc}"
        ) from exc


def replay_buffer_steps(path: str | os.PathLike[str]) -> int:
    """The step count stamped on a replay buffer file (ValueError for a file that is not one)."""
    with _opened(path) as z:
        return int(z["num_timesteps"])


def load_replay_buffer(buffer: Any, path: str | os.PathLike[str]) -> int:
    """Fill ``buffer`` (a fresh ``ReplayBuffer`` of the same size and spaces) from ``path``
    (never unpickles); returns the number of rows restored.

    Raises:
        ValueError: a file that is not a replay buffer, or one whose size, spaces or number
            of envs differ from ``buffer``'s (named in the message).
    """
    with _opened(path) as z:
        data = {k: z[k] for k in z.files}
    missing = {"pos", "full", "buffer_size", "num_timesteps", "observations"} - set(data)
    if missing:
        raise ValueError(f"{path} is not a valid replay buffer file: no {sorted(missing)}")
    size = int(data["buffer_size"])
    if size != buffer.buffer_size:
        raise ValueError(
            f"{path} holds a replay buffer of buffer_size={size}: this run's is "
            f"{buffer.buffer_size} (resume with the same buffer_size)"
        )
    pos, full = int(data["pos"]), bool(data["full"])
    filled = size if full else pos
    if not 0 <= pos < size:  # SB3 wraps pos to 0 when the buffer fills
        raise ValueError(f"{path} is not a valid replay buffer file: pos={pos}")
    for name in _ARRAYS:
        target = getattr(buffer, name, None)
        if target is None:
            continue
        if name not in data:
            raise ValueError(f"{path} is not a valid replay buffer file: no {name}")
        rows = data[name]
        if rows.shape != (filled, *target.shape[1:]):
            raise ValueError(
                f"{path}: {name} of shape {rows.shape}; this run's buffer needs "
                f"{(filled, *target.shape[1:])} (the same env, observation and n_envs)"
            )
        target[:filled] = rows
    buffer.pos, buffer.full = pos, full
    return filled
