import json
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest

from secr_env.cli import main, parse_overrides


def test_model_command_writes_loadable_scene(tmp_path, capsys):
    out = tmp_path / "secr.xml"
    assert main(["model", "--variant", "secr", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "248.6 mm" in printed and "kg" in printed
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.nu == 6 and m.camera("side_view").id >= 0 and m.geom("floor").id >= 0
    assert not list(tmp_path.glob(".*partial*"))  # the atomic write left no temporary file


def test_model_command_json_and_overrides(tmp_path, capsys):
    assert (
        main(
            [
                "model",
                "--variant",
                "ccecr",
                "--set",
                "n_disks=6",
                "--set",
                "stiffness_law=uniform",
                "--json",
            ]
        )
        == 0
    )
    s = json.loads(capsys.readouterr().out)
    assert s["n_disks"] == 6 and s["stiffness_law"] == "uniform"
    assert s["counts"]["hinge_joints"] == 4 * 5 and s["counts"]["slide_joints"] == 5
    assert s["length_m"] == pytest.approx(0.12)
    assert 0.01 < s["total_mass_kg"] < 1.0


@pytest.mark.parametrize(
    ("items", "match"),
    [
        (["k"], "NAME=VALUE"),
        (["q=1"], "unknown robot parameter"),
        (["n_disks=ten"], "n_disks"),
        (["gravity=maybe"], "gravity"),
    ],
)
def test_bad_overrides_raise(items, match):
    with pytest.raises(ValueError, match=match):
        parse_overrides(items)


def test_bad_value_exits_with_clear_error(tmp_path):
    out = tmp_path / "x.xml"
    r = subprocess.run(
        [sys.executable, "-m", "secr_env.cli", "model", "--set", "k=1.5", "-o", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 2
    assert "k=1.5" in r.stderr and "allowed" in r.stderr
    assert not out.exists()
    assert not (Path(tmp_path) / "MUJOCO_LOG.TXT").exists()


def test_top_level_help_lists_every_command():
    out = subprocess.run(
        [sys.executable, "-m", "secr_env.cli", "--help"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    for cmd in ("model", "demo", "validate", "train", "evaluate", "export"):
        assert cmd in out.stdout
