"""The standalone MJCF shipped in secr_env/mjcf/: plain MuJoCo loads it, it is the model the
package builds, and it equals a fresh generation."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from secr_env.cli import main
from secr_env.model import build_model, preset
from secr_env.model.standalone import KINDS, STANDALONE_PRESETS, shipped_path, standalone_xml

CASES = [(v, k) for v in STANDALONE_PRESETS for k in KINDS]


@pytest.mark.parametrize(("variant", "kind"), CASES)
def test_shipped_file_is_the_model_the_package_builds(variant, kind):
    path = shipped_path(variant, kind)
    plain = mujoco.MjModel.from_xml_path(str(path))  # no secr-env involved
    ours = build_model(preset(variant), scene=kind == "scene")
    for size in ("nq", "nv", "nu", "nbody", "ntendon", "neq", "nsensor"):
        assert getattr(plain, size) == getattr(ours, size), size
    names = [plain.body(i).name for i in range(plain.nbody)]
    assert names == [ours.body(i).name for i in range(ours.nbody)]
    # The same motion under the same full command: MJCF prints 6 significant digits (masses,
    # stiffnesses), which after 200 steps moved joints by up to 1.5e-6 rad; 1e-4 rad still
    # tells a different model apart.
    datas = []
    for m in (plain, ours):
        d = mujoco.MjData(m)
        d.ctrl[:] = m.actuator_ctrlrange[:, 1]
        for _ in range(200):
            mujoco.mj_step(m, d)
        datas.append(d)
    np.testing.assert_allclose(datas[0].qpos, datas[1].qpos, rtol=0, atol=1e-4)


@pytest.mark.parametrize(("variant", "kind"), CASES)
def test_shipped_file_equals_a_fresh_generation(variant, kind):
    text = shipped_path(variant, kind).read_text(encoding="utf-8")
    header = text.partition("\n")[0]
    if f"mujoco {mujoco.__version__} " not in header:
        pytest.skip(f"shipped with another mujoco ({header}); running {mujoco.__version__}")
    assert text == standalone_xml(variant, kind), "regenerate with `secr-env mjcf`"


def test_mjcf_command_writes_every_file(tmp_path, capsys):
    assert main(["mjcf", "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"{v}_{k}.xml" for v, k in CASES)
    assert capsys.readouterr().out.count("wrote ") == len(CASES)
