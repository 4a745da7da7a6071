import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import pytest  # noqa: E402

from secr_env.model import build_model, preset  # noqa: E402
from secr_env.sim import RobotIndex  # noqa: E402


class Sim:
    """A compiled robot with its data and index, for tests."""

    def __init__(self, variant: str = "secr", scene: bool = False, **overrides):
        self.params = preset(variant, **overrides)
        self.model = build_model(self.params, scene=scene)
        self.data = mujoco.MjData(self.model)
        self.idx = RobotIndex.from_model(self.model, self.params)

    def step(self, seconds: float) -> None:
        for _ in range(int(round(seconds / self.model.opt.timestep))):
            mujoco.mj_step(self.model, self.data)

    def warnings(self) -> int:
        return int(sum(w.number for w in self.data.warning))


@pytest.fixture
def make_sim():
    return Sim
