"""The wheel ships assets/ and xml_templates/ and works in a clean virtual environment."""

import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_installs_and_generates_both_robots(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run(
        [sys.executable, "-m", "build", "--wheel", "--outdir", str(dist), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (wheel,) = dist.glob("secr_env-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "secr_env/xml_templates/scene.xml" in names
    assert "secr_env/assets/computer_mouse.obj" in names
    assert "secr_env/xml_templates/grasp_scene.xml" in names
    assert {f"secr_env/hyperparams/{a}.yml" for a in ("ppo", "sac", "td3")} <= set(names)
    assert any(n.startswith("secr_env/policies/data/") and n.endswith(".npz") for n in names)

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    py = env_dir / "bin" / "python"
    subprocess.run(
        [str(py), "-m", "pip", "install", "--quiet", str(wheel)], check=True, capture_output=True
    )
    script = (
        "import secr_env.model as m, mujoco, pathlib\n"
        "import secr_env.model.generator as g\n"
        "assert 'site-packages' in str(g.template_path('scene.xml'))\n"
        "for v in ('secr', 'ccecr'):\n"
        "    model = m.build_model(m.preset(v))\n"
        "    d = mujoco.MjData(model); mujoco.mj_step(model, d)\n"
        "    print(v, model.nu)\n"
        # The grasp scene includes scene.xml and loads the mouse mesh from assets/.
        "import gymnasium as gym, secr_env\n"
        "env = gym.make('SECR-Grasp-v0', object='mouse'); obs, _ = env.reset(seed=0)\n"
        "print(len(secr_env.env_ids()))\n"
        # The shipped policy runs in the base install: no torch, no stable-baselines3.
        "import sys\n"
        "from secr_env.policies.trained import load_shipped\n"
        "actor = load_shipped('SECR-Grasp-v0')\n"
        "env = gym.make('SECR-Grasp-v0', **actor.metadata['env_kwargs'])\n"
        "a = actor.act(env.reset(seed=0)[0])\n"
        "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules\n"
        "print(a.shape[0])\n"
    )
    r = subprocess.run([str(py), "-c", script], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    # two poles per servo; 6 full-model ids and 4 of the fast model
    assert r.stdout.split() == ["secr", "6", "ccecr", "6", "10", "3"]
    out = tmp_path / "scene.xml"
    cli = env_dir / "bin" / "secr-env"
    r = subprocess.run(
        [str(cli), "model", "--variant", "ccecr", "-o", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert out.read_text().startswith("<mujoco")
