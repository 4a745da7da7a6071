"""Design-study sweeps: the same table from Ray and from the local engine, resume after a kill,
failed cells recorded, configuration errors before any work, and the cells' own contracts."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

yaml = pytest.importorskip("yaml")

from secr_env.studies.sweep import config_from_dict, load_config, run_sweep  # noqa: E402

# 4 cells: two sizes of the cylinder, each with a valid and an invalid k (a failing cell).
FOUR = {
    "study": "grasp",
    "grid": {"size_scale": [0.5, 1.0], "robot.k": [0.87, -1.0]},
    "fixed": {"object": "cylinder"},
    "seeds": 1,
}


def test_ray_gives_the_same_table_as_local_and_records_failed_cells(tmp_path: Path):
    pytest.importorskip("ray")
    config = config_from_dict(FOUR)
    local = run_sweep(config, tmp_path / "local", backend="local", progress=False)
    ray_run = run_sweep(config, tmp_path / "ray", backend="ray", workers=2, progress=False)
    assert local.table_path.read_text() == ray_run.table_path.read_text()
    assert local.failed == ray_run.failed == 2
    rows = local.rows
    assert [r["status"] for r in rows] == ["ok", "failed", "ok", "failed"]
    assert all(
        "invalid robot parameter k=-1.0" in r["error"] for r in rows if r["status"] == "failed"
    )
    assert all(r["outputs"]["held"] for r in rows if r["status"] == "ok")  # both sizes held
    # A second run resumes: nothing is run again, the table is unchanged.
    again = run_sweep(config, tmp_path / "local", backend="local", progress=False)
    assert again.ran == 0 and again.skipped == 4
    assert again.table_path.read_text() == local.table_path.read_text()


def test_resume_after_a_kill_loses_no_finished_cell_and_repeats_none(tmp_path: Path):
    """SIGKILL the sweep once two cells are in results.jsonl, then run it again: every cell
    is in the table once, and the cells finished before the kill are not run again."""
    cfg = tmp_path / "sweep.yml"
    cfg.write_text(
        yaml.safe_dump(
            {
                "study": "curl",
                "grid": {"robot.k": [0.85, 0.87, 0.9, 0.95, 1.0]},
                "fixed": {"duration_s": 1.0},
                "seeds": 1,
            }
        )
    )
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "secr_env.cli", "sweep", str(cfg), "--out", str(out)]
    cmd += ["--backend", "local", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    log = out / "results.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if log.is_file() and log.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    before = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
    assert 2 <= len(before) < 5, "the kill came too late to test a resume"
    result = run_sweep(load_config(cfg), out, backend="local", progress=False)
    assert result.skipped == len(before) and result.ran == 5 - len(before)
    ids = [json.loads(line)["cell_id"] for line in log.read_text().splitlines()]
    assert len(ids) == len(set(ids)) == 5  # none lost, none repeated
    assert [r["cell_id"] for r in result.rows[: len(before)]] == [r["cell_id"] for r in before]


def test_a_torn_last_line_is_dropped_on_resume(tmp_path: Path):
    config = config_from_dict(
        {"study": "curl", "grid": {"robot.k": [0.9, 1.0]}, "fixed": {"duration_s": 0.5}}
    )
    first = run_sweep(config, tmp_path, backend="local", progress=False)
    log = tmp_path / "results.jsonl"
    lines = log.read_text().splitlines(keepends=True)
    log.write_text(lines[0] + lines[1][: len(lines[1]) // 2])  # a kill mid-write
    again = run_sweep(config, tmp_path, backend="local", progress=False)
    assert again.ran == 1 and again.skipped == 1
    assert again.table_path.read_text() == first.table_path.read_text()


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"study": "nope"}, "invalid study='nope'"),
        ({"study": "grasp", "grid": {"colour": [1]}}, "invalid input 'colour' for study 'grasp'"),
        ({"study": "grasp", "grid": {"robot.kk": [1]}}, "'kk' is not a RobotParams field"),
        ({"study": "grasp", "grid": {"size_scale": 0.5}}, "'grid' must map input names to lists"),
        ({"study": "grasp", "seeds": 0}, "seeds=0: allowed a count >= 1"),
        ({"study": "grasp", "extra": 1}, "unknown key(s) ['extra']"),
        (
            {"study": "curl", "grid": {"level": [1]}, "fixed": {"level": 1}},
            "in both grid and fixed",
        ),
        ({"study": "grasp", "fixed": {"controller": "nope"}}, "invalid controller='nope'"),
        (
            {"study": "grasp", "fixed": {"controller": "shipped", "variant": "ccecr"}},
            "controller 'shipped' exists for variant 'secr' only",
        ),
        (
            {"study": "grasp", "fixed": {"controller": "tuned", "policy.wrap_rad": 1.2}},
            "policy.<arg> inputs are for controller 'contact_wrap'",
        ),
    ],
)
def test_configuration_errors_are_caught_before_any_cell_runs(data, message):
    with pytest.raises(ValueError) as exc:
        config_from_dict(data, "cfg.yml")
    assert message in str(exc.value)


def test_sweep_command_reports_user_errors_in_one_line(tmp_path: Path, capsys, monkeypatch):
    from secr_env.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.yml").write_text("study: grasp\ngrid: {colour: [1]}\n")
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "bad.yml", "--out", "o", "--backend", "local"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith("secr-env: error: bad.yml: invalid input")
    assert not (tmp_path / "o").exists()


def test_another_configuration_in_the_same_directory_is_refused(tmp_path: Path):
    run_sweep(
        config_from_dict({"study": "curl", "fixed": {"duration_s": 0.5}}),
        tmp_path,
        backend="local",
        progress=False,
    )
    other = config_from_dict({"study": "curl", "fixed": {"duration_s": 0.6}})
    with pytest.raises(ValueError, match="another configuration"):
        run_sweep(other, tmp_path, backend="local", progress=False)


def test_curl_order_follows_the_stiffness_law():
    """The material law closes the SECR's distal (softer) joints first, so the tip joint is the
    first to close; under the uniform law the tip does not lead (measured: middle joints)."""
    from secr_env.studies.cells import curl_cell

    material = curl_cell({"seed": 0, "robot.stiffness_law": "material"})
    uniform = curl_cell({"seed": 0, "robot.stiffness_law": "uniform"})
    assert material["n_closed"] == uniform["n_closed"] == 9
    assert material["first_closed_joint"] == 8
    assert uniform["first_closed_joint"] != 8
    assert material["first_close_time_s"] < uniform["first_close_time_s"]


def test_size_and_mass_reset_options_scale_the_object():
    import gymnasium as gym
    import numpy as np

    import secr_env  # noqa: F401

    env = gym.make("SECR-Grasp-v0", object="cylinder", randomize=False)
    u = env.unwrapped
    _, info1 = env.reset(seed=0)
    half1, pos1 = u.task.half_extents[0].copy(), np.array(info1["object_pos"])
    m1 = float(u.model.body_mass[u.task.objects["cylinder"].body])
    _, info2 = env.reset(seed=0, options={"size_scale": 2.0, "mass_scale": 3.0})
    half2, pos2 = u.task.half_extents[0], np.array(info2["object_pos"])
    np.testing.assert_allclose(half2, 2.0 * half1)
    assert float(u.model.body_mass[u.task.objects["cylinder"].body]) == pytest.approx(3.0 * m1)
    # the face towards the arm (-x) and the top (+z) stay where they were (world frame)
    from secr_env.tasks.grasp import world_half_extents

    w = world_half_extents(u.model, u.task.objects["cylinder"])
    np.testing.assert_allclose(pos2[0] - 2.0 * w[0], pos1[0] - w[0], atol=1e-12)
    np.testing.assert_allclose(pos2[2] + 2.0 * w[2], pos1[2] + w[2], atol=1e-12)
    with pytest.raises(ValueError, match="size_scale"):
        env.reset(seed=0, options={"size_scale": 0.01})
    with pytest.raises(ValueError, match="mouse"):
        env.reset(seed=0, options={"object": "mouse", "size_scale": 2.0})
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rate_per_s": 0.0}, "rate_per_s"),
        ({"wrap_rad": 7.0}, "wrap_rad"),
        ({"min_contacts": 0}, "min_contacts"),
        ({"squeeze": float("nan")}, "squeeze"),
        ({"steer_m": True}, "steer_m"),
        ({"push_limit_n": 0.0}, "push_limit_n"),
        ({"repull": -0.1}, "repull"),
        ({"repull_s": 0.0}, "repull_s"),
    ],
)
def test_contact_wrap_policy_rejects_bad_arguments(kwargs, message):
    from secr_env.policies import ContactWrapPolicy

    with pytest.raises(ValueError, match=message):
        ContactWrapPolicy(**kwargs)


def test_grasp_cell_reports_the_drawn_factors_and_applies_object_mass():
    from secr_env.studies.cells import grasp_cell

    dr = {"object_mass": [1.5, 2.0], "friction": [0.8, 0.9]}
    out = grasp_cell({"seed": 4, "object": "box", "domain_randomization": dr})
    assert 1.5 <= out["factor_object_mass"] <= 2.0 and 0.8 <= out["factor_friction"] <= 0.9
    assert out["object_mass_kg"] == pytest.approx(0.040 * out["factor_object_mass"])
    with pytest.raises(ValueError, match="not both"):
        grasp_cell({"seed": 4, "object": "box", "mass_scale": 2.0, "domain_randomization": dr})


def test_figures_and_summaries_of_a_table(tmp_path: Path):
    """A grasp table over size and k gives the envelope and the heat map; the envelope and
    payload summaries count held seeds per size and stop at the first mass not always held."""
    pytest.importorskip("matplotlib")
    from secr_env.studies.figures import envelope, payload, read_table, write_figures
    from secr_env.studies.sweep import write_table

    rows = []
    for k in (0.8, 0.9):
        for s in (0.5, 1.0, 2.0):
            for seed in (0, 1):
                held = s < 2.0 and not (k == 0.9 and s == 1.0 and seed == 1)
                rows.append(
                    {
                        "cell": len(rows), "cell_id": str(len(rows)), "status": "ok",
                        "in.object": "cylinder", "in.robot.k": k, "in.size_scale": s,
                        "in.seed": seed, "out.held": held,
                        "out.failure": "held" if held else "slip",
                        "out.object_half_x_m": 0.03 * s, "out.mass_ratio": s,
                    }
                )  # fmt: skip
    write_table(tmp_path / "results.csv", rows)
    table = read_table(tmp_path / "results.csv")
    curves = envelope(table)  # one curve per k (the other varied input)
    assert [(round(x), f, n) for x, f, n in curves[("secr", "cylinder", "0.8")]] == [
        (15, 1.0, 2),
        (30, 1.0, 2),
        (60, 0.0, 2),
    ]
    assert [f for _, f, _ in curves[("secr", "cylinder", "0.9")]] == [1.0, 0.5, 0.0]
    # payload: the same outcomes read as a mass sweep (mass_ratio = the scale), per k
    mass_rows = [
        {
            **{k: v for k, v in r.items() if k != "in.size_scale"},
            "in.mass_scale": r["in.size_scale"],
        }
        for r in table
    ]
    by_k = payload(mass_rows)
    assert by_k[("secr", "cylinder", "0.8")] == {
        "max_ratio_held": 1.0,
        "first_failure": "slip at 2.00",
    }
    assert by_k[("secr", "cylinder", "0.9")]["first_failure"] == "slip at 1.00"
    names = sorted(p.name for p in write_figures(tmp_path / "results.csv", tmp_path))
    assert names == ["envelope.png", "heatmap.png"]  # no payload bars: mass_scale not varied
    assert all((tmp_path / n).stat().st_size > 1000 for n in names)


def test_every_shipped_sweep_configuration_loads_and_its_cells_check():
    """The configurations under benchmarks/sweeps (the docs' commands) parse, and every cell's
    inputs are ones its study reads (no simulation)."""
    from secr_env.studies.cells import check_inputs
    from secr_env.studies.sweep import load_config

    paths = sorted((Path(__file__).parents[1] / "benchmarks" / "sweeps").glob("*.yml"))
    assert len(paths) >= 9
    for path in paths:
        config = load_config(path)
        for inputs in config.cells():
            check_inputs(config.study, inputs)
