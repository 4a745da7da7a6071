"""Bending and contraction tasks: reach a tip position or a robot length.

Targets are drawn from a table of reachable quasi-static poses, computed once per robot
parameter set by settling the robot under pseudo-random servo commands (fixed seed), so every
target can be reached.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from secr_env.model.params import RobotParams

# Quasi-static poses for target sampling: enough for variety, cheap enough to build at start-up.
_N_WORKSPACE_SAMPLES = 32
_SETTLE_S = 1.2


@dataclass(frozen=True)
class Workspace:
    """Reachable quasi-static poses: commands (normalised, (M, 3)), tip positions (m, (M, 3))
    and robot lengths (m, (M,))."""

    commands: np.ndarray
    tip_pos: np.ndarray
    length: np.ndarray


@functools.lru_cache(maxsize=16)
def reachable_workspace(params: RobotParams, mode: str) -> Workspace:
    """Settle the robot under sampled commands; ``mode`` is ``"bend"`` or ``"contract"``.

    ``bend`` samples all three servos (bending in any plane: unequal contraction tendons bend
    the chain across the bending tendon's plane); ``contract`` keeps the bending servo at rest
    for half of the samples and pulls both contraction servos, so that every target needs
    contraction.
    """
    from secr_env.sim.simulation import Simulation, frame_skip_for

    sim = Simulation(params, frame_skip=frame_skip_for(0.02, params.timestep_s))
    rng = np.random.default_rng(12345)
    n = _N_WORKSPACE_SAMPLES
    if mode == "bend":
        cmds = rng.uniform(-1.0, 1.0, size=(n, 3))
    elif mode == "contract":
        con = rng.uniform(-0.2, 1.0, size=(n, 1))
        bend = np.where(rng.uniform(size=(n, 1)) < 0.5, -1.0, rng.uniform(-1.0, 0.6, (n, 1)))
        cmds = np.hstack([bend, con, con])
    else:
        raise ValueError(f"invalid mode={mode!r}: allowed 'bend' or 'contract'")
    tips, lengths = [], []
    steps = int(round(_SETTLE_S / sim.control_dt))
    for c in cmds:
        sim.reset()
        target = sim.action_to_angle(c)
        for _ in range(steps):
            if sim.step(target):
                raise RuntimeError(f"workspace sample diverged for command {c}")
        tips.append(sim.idx.tip_pos(sim.data))
        lengths.append(sim.idx.length(sim.data))
    return Workspace(cmds.astype(float), np.array(tips), np.array(lengths))
