"""Smoke tests of the benchmark suite (benchmarks/): tiny sizes, keys and sane numbers only.

Timings are not checked against targets here (the machine is shared and the runs are short);
the tests check that each benchmark runs, reports positive finite rates, and that the simulator
comparisons report a tip position. PyElastica is an optional dependency (``.[bench]``): its
test is skipped when it is not installed.
"""

from __future__ import annotations

import importlib.util
import json
import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))

import bench_flexcomp  # noqa: E402
import bench_pyelastica  # noqa: E402
import bench_scaling  # noqa: E402
import run_all  # noqa: E402
import tendon_job  # noqa: E402

SIM_S = 0.1  # s of the tendon job: enough to exercise every code path


def _positive_finite(x: object) -> bool:
    return isinstance(x, int | float) and math.isfinite(x) and x > 0


def _tip_ok(tip: object) -> bool:
    return (
        isinstance(tip, list) and len(tip) == 3 and all(math.isfinite(v) for v in tip)  # type: ignore[arg-type]
    )


def test_ours_on_the_tendon_job() -> None:
    res = tendon_job.run_ours(repeats=1, sim_s=SIM_S)
    assert _positive_finite(res.steps_per_s) and _positive_finite(res.realtime_factor)
    assert _tip_ok(res.tip_pos_m)
    # Hanging tip down from the mount: the tip starts one robot length below it.
    assert res.tip_pos_m[2] == pytest.approx(0.46 - tendon_job.job_params().length_m(), abs=5e-3)


@pytest.mark.parametrize("variant", ["secr", "secr_planar"])
def test_the_tendon_job_curls_the_robot(variant: str) -> None:
    """The whole 5 s job: the tension bends the arm (the job's first MuJoCo model did not bend
    at all once the servo had a second pole: its position loop cancelled the tension). Both
    models end within 1 mm of the tip measured before the two-pole servo (54.3, 0, 240.8 mm)."""
    res = tendon_job.run_ours(repeats=0, variant=variant)
    assert res.extra["curl_deg"] > 90.0
    np.testing.assert_allclose(res.tip_pos_m, [0.0543, 0.0, 0.2408], atol=1e-3)


def test_equivalent_rod_matches_the_joints() -> None:
    eq = tendon_job.equivalent_rod(tendon_job.job_params())
    # The material law's joint stiffness scales like a solid cone's EI (r^4): one modulus.
    assert eq["bend_modulus_spread"] < 1e-9
    assert 1e3 < eq["bend_modulus_pa"] < 1e6


def test_flexcomp_reports_rates_and_tip() -> None:
    res = bench_flexcomp.run(quick=True, repeats=1, sim_s=SIM_S)
    assert res["status"] == "ok", res
    theirs = res["theirs"]
    for key in ("steps_per_s", "realtime_factor", "mj_step_steps_per_s"):
        assert _positive_finite(theirs[key]), key
    assert _positive_finite(res["speedup_wall"])
    assert _tip_ok(theirs["tip_pos_m"]) and _tip_ok(res["ours"]["tip_pos_m"])
    assert "carries_load" in res and isinstance(bench_flexcomp.table(res), str)


@pytest.mark.skipif(
    importlib.util.find_spec("elastica") is None, reason="pyelastica not installed (.[bench])"
)
def test_pyelastica_reports_rates_and_tip() -> None:
    res = bench_pyelastica.run(quick=True, repeats=1, sim_s=SIM_S)
    assert res["status"] == "ok", res
    assert _positive_finite(res["theirs"]["steps_per_s"])
    assert _positive_finite(res["speedup_wall"])
    assert _tip_ok(res["theirs"]["tip_pos_m"])
    assert res["jit_warmup_s"] >= 0.0


def test_pyelastica_missing_is_skipped(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(bench_pyelastica, "available", lambda: (False, "not installed"))
    res = bench_pyelastica.run(quick=True)
    assert res["status"] == "skipped" and res["reason"] == "not installed"
    assert bench_pyelastica.table(res).startswith("skipped")


def test_scaling_pieces() -> None:
    row = bench_scaling.disk_case("ccecr", 5, sim_s=0.02, repeats=1)
    assert row["status"] == "ok" and _positive_finite(row["steps_per_s"])
    vec = bench_scaling.vec_rate("SECR-Bend-v0", 1, "sync", steps=10, repeats=1)
    assert _positive_finite(vec["env_steps_per_s"])
    mem = bench_scaling.memory("CCECR-Bend-v0", 1)
    assert math.isfinite(mem["rss_per_env_mb"]) and mem["process_rss_mb"] > 0


def test_run_all_writes_report(tmp_path: Path) -> None:
    rc = run_all.main(
        ["--out-dir", str(tmp_path), "--quick", "--only", "flexcomp", "--sim-s", str(SIM_S)]
    )
    assert rc == 0
    record = json.loads((tmp_path / "benchmarks.json").read_text(encoding="utf-8"))
    assert set(record) >= {"environment", "sections", "summary", "total_wall_s", "quick"}
    sec = record["sections"]["flexcomp"]
    assert sec["status"] == "ok"
    assert _positive_finite(sec["result"]["theirs"]["steps_per_s"])
    assert _tip_ok(sec["result"]["theirs"]["tip_pos_m"])
    assert _positive_finite(record["summary"]["vs_flexcomp"]["speedup_wall"])
    md = (tmp_path / "benchmarks.md").read_text(encoding="utf-8")
    assert "## Summary" in md and "flexcomp" in md
    # Atomic writes leave no temporary files behind.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["benchmarks.json", "benchmarks.md"]


@pytest.mark.slow
@pytest.mark.skipif(
    importlib.util.find_spec("mujoco_warp") is None, reason="needs secr-env[warp] (mujoco-warp)"
)
def test_warp_agreement_benchmark_writes_its_table(tmp_path: Path) -> None:
    import bench_warp_agreement

    out = tmp_path / "agreement.json"
    argv = ["--objects", "cylinder", "--multiccd", "false", "--start-step", "84"]
    assert bench_warp_agreement.main([*argv, "--end-step", "87", "--json", str(out)]) == 0
    record = json.loads(out.read_text(encoding="utf-8"))
    (cell,) = record["cells"]
    assert cell["object"] == "cylinder" and cell["multiccd"] is False
    assert cell["rows"] == 2 * 3  # 2 worlds x 3 steps
    assert math.isfinite(cell["tip_err_m_max_all_rows"]) and cell["tip_err_m_max_all_rows"] < 1e-3
    with pytest.raises(SystemExit):
        bench_warp_agreement.main(["--multiccd", "maybe"])


def test_vector_benchmark_writes_rates_and_accountings(tmp_path: Path) -> None:
    """bench_vector.py, tiny: every requested mode reports a positive finite rate and both
    CPU-time splits are positive."""
    import bench_vector

    out = tmp_path / "vector.json"
    argv = ["--env", "SECR-Grasp-v0", "--modes", "single,sync,cpu", "--ks", "2"]
    argv += ["--steps", "4", "--rounds", "1", "--cpu-accounting", "2", "--host-accounting", "2"]
    argv += ["--physics-scaling", "2"]
    assert bench_vector.main([*argv, "--json", str(out)]) == 0
    res = json.loads(out.read_text(encoding="utf-8"))
    rates = res["steps_per_s"]
    assert set(rates) == {"single", "sync", "cpu"}
    for mode, row in rates.items():
        v = row["1" if mode == "single" else "2"]
        assert isinstance(v, float) and math.isfinite(v) and v > 0, (mode, row)
    split = res["host_accounting"]["cpu"]
    assert split["physics_cpu_s_per_step"] > 0 and split["rest_cpu_s_per_step"] > 0
    assert res["cpu_accounting"]["estimated_speedup_2_cores"] > 0
    scaling = res["physics_scaling"]
    assert scaling["one_thread_world_steps_per_s"] > 0 and scaling["scaling"] > 0


def test_grasp_robustness_reports_rates_and_cone_use(tmp_path):
    import grasp_robustness

    out = tmp_path / "r.json"
    argv = ["--envs", "SECR-Grasp-v0", "--objects", "duster", "--episodes", "1", "--seed", "200"]
    assert grasp_robustness.main([*argv, "--noise", "0", "--cone", "--json", str(out)]) == 0
    (row,) = json.loads(out.read_text())
    assert row["episodes"] == 1 and row["held"] in (0, 1) and 0 <= row["ci95"][0] <= 1
    assert 0.0 <= row["cone_limit_fraction"] <= 1.0
    if row["contact_steps"]:  # the decomposition of the cone use
        assert 0.0 <= row["sliding_limit_fraction"] <= row["cone_limit_fraction"]
        assert 0.0 <= row["cone_limit_force_fraction"] <= 1.0
        if row["cone_limit_fraction"] > 0:
            assert sum(row["cone_limit_dominant"].values()) == pytest.approx(1.0)
    # the closed-loop grasp, one episode 10 mm off along y
    argv += ["--noise", "", "--offsets", "0.01", "--policy", "closed-loop", "--json", str(out)]
    assert grasp_robustness.main(argv) == 0
    rows = json.loads(out.read_text())
    assert len(rows) == 6 and {r["policy"] for r in rows} == {"closed-loop"}
    assert {r["offset"] for r in rows} == {f"{a}:{d:+g}" for a in "xyz" for d in (0.01, -0.01)}
    # the contact-closed wrap with its arguments, on the printed robot's law
    argv = ["--envs", "SECR-Grasp-v0", "--objects", "box", "--episodes", "1", "--noise", "0"]
    kw = ["--policy", "contact-wrap", "--policy-kwargs", '{"push_limit_n": 0.6, "repull": 0.2}']
    law = ["--env-kwargs", '{"robot": {"stiffness_law": "material"}}', "--json", str(out)]
    assert grasp_robustness.main([*argv, *kw, *law]) == 0
    (row,) = json.loads(out.read_text())
    assert row["policy"] == "contact-wrap" and row["held"] in (0, 1)
    # user errors, before any work
    assert grasp_robustness.main(["--episodes", "0"]) == 2
    assert grasp_robustness.main(["--policy-kwargs", '{"repull": 0.1}']) == 2  # open loop
    assert grasp_robustness.main([*kw[:3], '{"repull": -1}']) == 2
    assert grasp_robustness.main([*kw[:3], '{"nope": 1}']) == 2


def test_servo_response_compares_the_ideal_and_the_two_pole_servo(tmp_path):
    import servo_response

    out = tmp_path / "s.json"
    assert servo_response.main(["--json", str(out)]) == 0
    r = json.loads(out.read_text())
    # the ideal servo's spikes against the lagged servo's smooth tension (docs/grasp-physics.md)
    assert r["ideal/noise"]["tension_max_n"] > 5 * r["servo/noise"]["tension_max_n"]
    assert r["servo/noise"]["slack_fraction"] == 0.0


def _duster_grid(tmp_path: Path, *extra: str) -> list[dict]:
    """The design grid's rows for the duster (uniform law) at its tuned pose and 190 mm lower,
    below the arm's tip, one episode per cell."""
    import grasp_design_grid

    out = tmp_path / "g.json"
    argv = ["--law", "uniform", "--object", "duster", "--x", "0.06", "--z", "0.39,0.2"]
    assert grasp_design_grid.main([*argv, *extra, "--episodes", "1", "--json", str(out)]) == 0
    return json.loads(out.read_text())


def test_grasp_design_grid_counts_every_cell(tmp_path):
    import grasp_design_grid

    rows = _duster_grid(tmp_path, "--levels", "0.2")
    assert [(r["z_m"], r["episodes"]) for r in rows] == [(0.39, 1), (0.2, 1)]
    # the duster's tuned pose holds; below the arm's tip nothing is held
    assert rows[0]["held"] == 1 and rows[1]["held"] == 0
    assert grasp_design_grid.main(["--levels", "3"]) == 2


def test_grasp_design_grid_contact_wrap_finds_its_own_level(tmp_path):
    rows = _duster_grid(tmp_path, "--policy", "contact-wrap")
    assert [r["z_m"] for r in rows] == [0.39, 0.2]  # one cell per pose: --levels is not used
    # at the tuned pose the wrap closes part-way (the arm touches the duster) and holds it;
    # below the tip the arm never touches it: no level, nothing held
    assert rows[0]["held"] == 1 and 0.0 < rows[0]["level"] < 1.0
    assert rows[1]["held"] == 0 and rows[1]["level"] is None


def test_run_all_speed_and_vector_sections(tmp_path: Path) -> None:
    rc = run_all.main(["--out-dir", str(tmp_path), "--quick", "--only", "speed", "vector"])
    assert rc == 0
    record = json.loads((tmp_path / "benchmarks.json").read_text(encoding="utf-8"))
    speed = record["sections"]["speed"]["result"]["results"]
    for rows in speed.values():
        assert rows["levers off"]["ratio"] == 1.0  # the baseline of its own run
        assert all(_positive_finite(r["steps_per_s"]) for r in rows.values())
        assert set(rows) == {"levers off", "dense", "dense, multiccd off", "planar"}
    vector = record["sections"]["vector"]["result"]["steps_per_s"]
    assert _positive_finite(vector["single"]["1"]) and _positive_finite(vector["cpu"]["2"])
    md = (tmp_path / "benchmarks.md").read_text(encoding="utf-8")
    assert "bench_speed.py" in md and "bench_vector.py" in md


def test_compare_section_names_the_refs_own_id() -> None:
    rows = {
        "SECR-Bend-v0": {"this_steps_per_s": 2.0, "ref_steps_per_s": 1.0, "ratio": 2.0},
        "SECRPlanar-Grasp-v0": {
            "this_steps_per_s": 3.0,
            "ref_steps_per_s": 1.0,
            "ratio": 3.0,
            "ref_id": "SECR-Grasp-v0",
        },
    }
    res = {"this_commit": "a" * 40, "ref": "v0", "ref_commit": "b" * 40, "rounds": 1}
    md = run_all._compare_md(res | {"steps": 10, "rows": rows})
    assert "| SECR-Bend-v0 | 2 | 1 | 2.00 |" in md
    assert "| SECRPlanar-Grasp-v0 (ref: SECR-Grasp-v0) | 3 | 1 | 3.00 |" in md


def test_compare_ref_runs_both_trees(tmp_path: Path) -> None:
    import subprocess

    import compare_ref

    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=BENCH.parent
    ).stdout.strip()
    if not head:
        pytest.skip("not a git checkout")
    record = compare_ref.compare("HEAD", ["SECR-Bend-v0"], steps=10, rounds=1)
    assert record["ref_commit"] == head
    row = record["rows"]["SECR-Bend-v0"]
    assert _positive_finite(row["this_steps_per_s"]) and _positive_finite(row["ref_steps_per_s"])
    assert row["ratio"] == pytest.approx(row["this_steps_per_s"] / row["ref_steps_per_s"])
    # The temporary worktree is gone again.
    listed = subprocess.run(
        ["git", "worktree", "list"], capture_output=True, text=True, cwd=BENCH.parent
    )
    assert "secr_ref_" not in listed.stdout
    # --vector-host K: the batched env's host seconds per world step, the ratio ref / this
    record = compare_ref.compare("HEAD", ["SECR-Bend-v0"], steps=3, rounds=1, vector_k=2)
    row = record["rows"]["SECR-Bend-v0"]
    this, ref = row["this_host_s_per_world_step"], row["ref_host_s_per_world_step"]
    assert _positive_finite(this) and _positive_finite(ref) and record["vector_k"] == 2
    assert row["ratio"] == pytest.approx(ref / this)
    # --physics --ref-jacobian sparse: mj_step's time per step; only the ref's model changed
    record = compare_ref.compare(
        "HEAD", ["SECR-Bend-v0"], steps=3, rounds=1, physics=True, ref_jacobian="sparse"
    )
    row = record["rows"]["SECR-Bend-v0"]
    this, ref = row["this_s_per_physics_step"], row["ref_s_per_physics_step"]
    assert _positive_finite(this) and _positive_finite(ref) and record["physics"]
    assert row["ratio"] == pytest.approx(ref / this)
    assert row["jacobians"] == {"this": "mjJAC_DENSE", "ref": "mjJAC_SPARSE"}
    with pytest.raises(ValueError, match="ref_jacobian"):
        compare_ref.compare("HEAD", ["SECR-Bend-v0"], steps=3, rounds=1, ref_jacobian="fast")
    # --ref-ids: the ref runs another id (the full model against this tree's fast model);
    # --load random: random actions on a grasp id too
    record = compare_ref.compare(
        "HEAD",
        ["SECRPlanar-Grasp-v0"],
        steps=3,
        rounds=1,
        physics=True,
        ref_ids=["SECR-Grasp-v0"],
        load="random",
    )
    row = record["rows"]["SECRPlanar-Grasp-v0"]
    assert row["ref_id"] == "SECR-Grasp-v0" and record["load"] == "random"
    this, ref = row["this_s_per_physics_step"], row["ref_s_per_physics_step"]
    assert _positive_finite(this) and _positive_finite(ref)
    assert row["ratio"] == pytest.approx(ref / this)
    with pytest.raises(ValueError, match="ref_ids"):
        compare_ref.compare("HEAD", ["SECR-Bend-v0"], steps=3, rounds=1, ref_ids=["a", "b"])
    with pytest.raises(ValueError, match="load"):
        compare_ref.compare("HEAD", ["SECR-Bend-v0"], steps=3, rounds=1, load="noisy")


@pytest.mark.slow
@pytest.mark.skipif(
    importlib.util.find_spec("mujoco_warp") is None, reason="needs secr-env[warp] (mujoco-warp)"
)
def test_gpu_command_runs_on_warps_cpu_device(tmp_path: Path) -> None:
    import bench_gpu

    out = tmp_path / "gpu.json"
    argv = ["--ids", "SECRPlanar-Grasp-v0", "--device", "cpu", "--ks", "2", "--steps", "3"]
    argv += ["--rounds", "1", "--agreement-steps", "2", "--json", str(out)]
    assert bench_gpu.main(argv) == 0
    rec = json.loads(out.read_text(encoding="utf-8"))["ids"]["SECRPlanar-Grasp-v0"]
    assert _positive_finite(rec["warp_env_steps_per_s"]["2"])
    assert _positive_finite(rec["single_env_steps_per_s"])
    assert rec["agreement"]["rows"] == 2 * 2  # 2 worlds x 2 steps
    assert rec["agreement_tip_err_m_max"] < 1e-3


@pytest.mark.slow
def test_select_checkpoint_scores_every_checkpoint_per_object(tmp_path, monkeypatch, capsys):
    pytest.importorskip("stable_baselines3")
    import select_checkpoint

    from secr_env.training import TrainConfig, train

    hp = tmp_path / "tiny.yml"
    hp.write_text(
        "default:\n  policy: MlpPolicy\n  n_timesteps: 128\n  n_steps: 64\n  batch_size: 64\n"
        "  n_epochs: 1\n"
        '  normalize: true\n  policy_kwargs: "dict(net_arch=dict(pi=[16], vf=[16]))"\n'
    )
    cfg = TrainConfig(
        env="SECR-Grasp-v0",
        algo="ppo",
        timesteps=128,
        n_envs=1,
        seed=0,
        conf_file=str(hp),
        log_dir=str(tmp_path / "logs"),
        save_freq=64,
        progress=False,
    )
    train(cfg)
    run = tmp_path / "logs" / "SECR-Grasp-v0_ppo_s0"
    out = tmp_path / "select.json"
    argv = [str(run), "--screen-episodes", "1", "--episodes", "1", "--top", "1", "--jobs", "2"]
    monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", *argv, "--json", str(out)])
    select_checkpoint.main()
    record = json.loads(out.read_text())
    assert record["env"] == "SECR-Grasp-v0" and record["validation_seeds"] == [3000, 3000]
    assert [r["steps"] for r in record["screened"]] == [64, 128]
    (best,) = record["ranked"]
    assert set(best["per_object"]) == {"box", "mouse", "duster", "cylinder"}
    # 128 steps of PPO are no grasp: random actions held none of 400 held-out objects
    assert best["worst"] == 0.0 and best["mean"] == 0.0
    # a directory without checkpoints is a one-line usage error, before any work
    monkeypatch.setattr(
        sys, "argv", ["select_checkpoint.py", str(run), "--min-steps", "1000000000"]
    )
    with pytest.raises(SystemExit) as exc:
        select_checkpoint.main()
    assert exc.value.code == 2 and "--min-steps" in capsys.readouterr().err
    monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", str(run), "--jobs", "0"])
    with pytest.raises(SystemExit) as exc:
        select_checkpoint.main()
    assert exc.value.code == 2 and "--jobs" in capsys.readouterr().err
    for bad in (
        ["--screen-size-scale", "9"],
        ["--screen-size-scale", "1.1", "--screen-object", "mouse"],
    ):
        monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", str(run), *bad])
        with pytest.raises(SystemExit) as exc:
            select_checkpoint.main()
        assert exc.value.code == 2 and "--screen-size-scale" in capsys.readouterr().err
    # bad --env-kwargs, and runs that recorded different env kwargs without it
    for bad in ("{not json", "[1]", '{"size_range": [0.9, 3.0]}', '{"no_such_kwarg": 1}'):
        monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", str(run), "--env-kwargs", bad])
        with pytest.raises(SystemExit) as exc:
            select_checkpoint.main()
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert err.startswith("secr-env: error: invalid") and err.count("\n") == 1, err
    other = tmp_path / "wider" / run.name  # same name: labelled by the parent
    shutil.copytree(run, other)
    cfg_file = other / "config.json"
    recorded = json.loads(cfg_file.read_text())
    recorded["args"]["env_kwargs"] = {"size_range": [0.9, 1.15]}
    cfg_file.write_text(json.dumps(recorded))
    monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", str(run), str(other)])
    with pytest.raises(SystemExit) as exc:
        select_checkpoint.main()
    assert exc.value.code == 2 and "--env-kwargs" in capsys.readouterr().err
    argv = [str(run), str(other), "--screen-episodes", "1", "--episodes", "1", "--top", "1"]
    argv += ["--min-steps", "128", "--env-kwargs", "{}"]
    monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", *argv, "--json", str(out)])
    select_checkpoint.main()
    record = json.loads(out.read_text())
    assert record["env_kwargs"] == {} and len(record["screened"]) == 2
    printed = capsys.readouterr().out
    assert f"logs/{run.name}" in printed and f"wider/{run.name}" in printed
    # the screen at the top of the size draw is recorded with the scores
    argv = [str(run), "--screen-episodes", "1", "--episodes", "1", "--top", "1"]
    argv += ["--screen-size-scale", "1.1", "--min-steps", "128"]
    monkeypatch.setattr(sys, "argv", ["select_checkpoint.py", *argv, "--json", str(out)])
    select_checkpoint.main()
    record = json.loads(out.read_text())
    assert record["screen_reset_options"] == {"size_scale": 1.1}
    assert [r["steps"] for r in record["screened"]] == [128]
    assert "box at size x1.1" in capsys.readouterr().out
