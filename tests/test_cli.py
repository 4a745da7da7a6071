import json
import os
import stat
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
    assert r.stderr.startswith("secr-env: error: ") and len(r.stderr.splitlines()) == 1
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


# --- one error convention: ``secr-env: error: MESSAGE``, one line on stderr, exit status 2 ------
def _error_line(capsys, argv: list[str]) -> str:
    """Run ``secr-env ARGV`` in-process; assert it failed as a user error; return the line."""
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    captured = capsys.readouterr()
    assert captured.err.endswith("\n") and len(captured.err.splitlines()) == 1, captured.err
    assert captured.err.startswith("secr-env: error: "), captured.err
    return captured.err.rstrip("\n")


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (  # argparse's own wording of the choices varies between Python versions
            ["model", "--variant", "octopus"],
            "secr-env: error: argument --variant: invalid choice: 'octopus' ...",
        ),
        (
            ["model", "--set", "n_disks=ten"],
            "secr-env: error: invalid value for n_disks: 'ten' is not a <class 'int'>",
        ),
        (["demo", "dance"], "secr-env: error: argument demo: invalid choice: 'dance' ..."),
        (
            ["demo", "curl", "--video", "x.mp4", "--width", "0"],
            "secr-env: error: invalid width=0: allowed an integer >= 1",
        ),
        (
            ["demo", "curl", "--policy", "trained"],
            "secr-env: error: invalid env_id='SECR-Bend-v0': a shipped policy exists for "
            "['CCECR-Grasp-v0', 'SECR-Grasp-v0']",
        ),
        (["evaluate"], "secr-env: error: give the model once, as MODEL or --model MODEL"),
        (
            ["evaluate", "shipped", "--env", "SECR-Grasp-v0", "--episodes", "0"],
            "secr-env: error: invalid episodes=0: allowed an integer >= 1",
        ),
        (
            ["evaluate", "shipped", "--env", "SECR-Grasp-v0", "--env-kwargs", "[1]"],
            "secr-env: error: argument --env-kwargs: must be a JSON object",
        ),
        (
            ["export", "m.zip", "m.npz", "--test-episodes", "-1"],
            "secr-env: error: invalid test_episodes=-1: allowed an integer >= 0",
        ),
        (
            ["export", "m.zip", "m.npz"],
            "secr-env: error: invalid model='m.zip': no such checkpoint",
        ),
    ],
)
def test_user_errors_are_one_line_with_exit_status_2(capsys, tmp_path, monkeypatch, argv, line):
    monkeypatch.chdir(tmp_path)
    got = _error_line(capsys, argv)
    if line.endswith(" ..."):
        assert got.startswith(line[: -len(" ...")]), got
    else:
        assert got == line
    assert not list(tmp_path.iterdir())  # nothing was written


def test_errors_from_files_and_envs_are_one_line(capsys, tmp_path):
    missing = tmp_path / "missing.npz"
    argv = ["evaluate", str(missing), "--env", "SECR-Bend-v0"]
    assert _error_line(capsys, argv) == f"secr-env: error: no policy file at {missing}"
    argv = ["evaluate", "shipped", "--env", "SECR-Grasp-v0", "--env-kwargs", '{"colour": 1}']
    line = _error_line(capsys, argv)
    assert line.startswith("secr-env: error: invalid env_kwargs for SECR-Grasp-v0: ")
    assert "colour" in line
    line = _error_line(capsys, ["validate", "--out", str(tmp_path / "v")])
    assert "variant" in line


def test_video_without_a_rendering_backend_is_a_user_error(capsys, tmp_path, monkeypatch):
    """MuJoCo reads MUJOCO_GL when it is imported, so the command cannot set it; it says so
    before the episode starts."""
    monkeypatch.setenv("MUJOCO_GL", "disable")
    video = tmp_path / "v.mp4"
    for argv in (
        ["demo", "curl", "--video", str(video)],
        ["evaluate", "shipped", "--env", "SECR-Grasp-v0", "--video", str(video)],
    ):
        line = _error_line(capsys, argv)
        assert line.startswith(f"secr-env: error: invalid video='{video}': rendering is off")
        assert "MUJOCO_GL=egl" in line
    assert not list(tmp_path.iterdir())


def test_model_command_leaves_no_mujoco_log(tmp_path):
    """The MuJoCo warning handler is installed by the simulation layer only; compiling a scene
    (``model``, no simulation) writes no MUJOCO_LOG.TXT either."""
    r = subprocess.run(
        [sys.executable, "-m", "secr_env.cli", "model", "--variant", "ccecr", "-o", "s.xml"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.xml"]


# --- output paths (atomic writes) ------------------------------------------------------------


def test_atomic_write_follows_symlinks_and_keeps_permissions(tmp_path):
    from secr_env._io import write_text_atomic

    real = tmp_path / "real.xml"
    real.write_text("old")
    real.chmod(0o600)
    link = tmp_path / "link.xml"
    link.symlink_to(real)
    write_text_atomic(link, "new")
    assert link.is_symlink() and link.resolve() == real  # the link stays a link
    assert real.read_text() == "new"
    assert stat.S_IMODE(real.stat().st_mode) == 0o600  # not widened to 0644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.xml", "real.xml"]


def test_atomic_write_refuses_fifos_and_directories(tmp_path):
    from secr_env._io import check_output_path, write_text_atomic

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for bad in (fifo, tmp_path):
        with pytest.raises(ValueError, match="regular file|directory"):
            write_text_atomic(bad, "x")
        with pytest.raises(ValueError, match="invalid out="):
            check_output_path(bad, "out")
    assert stat.S_ISFIFO(fifo.stat().st_mode)  # still a FIFO
    assert (
        check_output_path(tmp_path / "new" / "file.json", "out") == tmp_path / "new" / "file.json"
    )


def test_model_output_to_a_directory_is_one_line_error(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "secr_env.cli", "model", "-o", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert r.stderr.startswith("secr-env: error: invalid --output=") and r.stderr.count("\n") == 1


def test_demo_checks_its_output_paths_before_the_episode(tmp_path):
    from secr_env.demo import run_demo

    with pytest.raises(ValueError, match="invalid json_path="):
        run_demo("curl", json_path=tmp_path, progress=False)


def test_view_without_a_display_is_one_line_error(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(SystemExit) as exc:
        main(["view", "--variant", "ccecr"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("secr-env: error: secr-env view opens MuJoCo's interactive viewer")
    assert err.count("\n") == 1
    with pytest.raises(SystemExit):  # bad parameters are reported first, display or not
        main(["view", "--set", "n_disks=1"])
    assert "n_disks" in capsys.readouterr().err
