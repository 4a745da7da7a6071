"""Run every benchmark and write one Markdown report and one JSON record.

    python benchmarks/run_all.py --out-dir DIR [--quick] [--only NAME ...] [--sim-s S]

Sections, each run in its own Python process (so that one benchmark's threads, monkeypatches,
memory and numba state cannot affect another, and a crash is reported instead of ending the
run), in this order:

* ``model``: ``bench_model.py``: steps/s and real-time factor of each preset on the 5 s curl,
  the disk-count sweep and where the step time goes;
* ``envs``: ``bench_envs.py``: env steps/s, environment overhead, 2-worker SubprocVecEnv;
* ``scaling``: ``bench_scaling.py``: cost against disks (5-40) and parallel environments, 1 and
  2 workers per id, memory per environment;
* ``flexcomp``: ``bench_flexcomp.py``: ours against MuJoCo's native 1D flex rod on the
  tendon job (``tendon_job.py``);
* ``pyelastica``: ``bench_pyelastica.py``: ours against a PyElastica Cosserat rod on the same job
  (skipped, with the reason, when ``pyelastica`` is not installed: ``pip install -e ".[bench]"``).

``DIR/benchmarks.md`` has a table per section and a summary of the targets (>= 100x PyElastica,
>= 1x the flex rod, for the same simulated time); ``DIR/benchmarks.json`` has every number. Both
are written atomically (temporary file + ``os.replace``). ``--quick`` is a smoke run (under two
minutes on 2 cores): fewer cases, one repeat, 2 rod elements per disk, no step-size sweeps, and
a 1 s tendon job. Timing numbers from a quick run are not comparable with a full run.

Run with ``nice -n 10`` on a shared machine; every ratio in the report compares numbers
measured in the same process, close in time.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SECTIONS = (
    "model",
    "envs",
    "speed",
    "vector",
    "scaling",
    "tradeoffs",
    "agreement",
    "flexcomp",
    "pyelastica",
)
#: Sections of ``--compare REF`` (this checkout against a git ref, side by side).
COMPARE = "compare"
QUICK_SIM_S = 1.0
"""Length of the tendon job in a quick run, s (the full job is 5 s)."""
TARGET_VS_PYELASTICA = 100.0
TARGET_VS_FLEXCOMP = 1.0


def _commands(
    quick: bool, sim_s: float | None, compare_ref: str | None = None
) -> dict[str, list[str]]:
    job_s = sim_s if sim_s is not None else (QUICK_SIM_S if quick else None)
    job = [] if job_s is None else ["--sim-s", str(job_s)]
    q = ["--quick"] if quick else []
    if quick:  # two ids, short; the scaling section covers workers
        envs = ["--steps", "200", "--repeats", "1", "--ids", "SECR-Bend-v0", "SECR-Grasp-v0"]
        envs.append("--no-subproc")
    else:
        envs = [] if importlib.util.find_spec("stable_baselines3") else ["--no-subproc"]
    speed = ["--steps", "60", "--rounds", "1", "--robots", "SECR"] if quick else []
    vector = ["--modes", "single,cpu", "--ks", "2" if quick else "16"]
    vector += ["--steps", "20", "--rounds", "1"] if quick else []
    agreement = ["--objects", "box", "--multiccd", "false", "--start-step", "120"]
    agreement += ["--end-step", "130" if quick else "250"]
    commands = {
        "model": ["bench_model.py", *q],
        "envs": ["bench_envs.py", *envs],
        "speed": ["bench_speed.py", *speed],
        "vector": ["bench_vector.py", *vector],
        "scaling": ["bench_scaling.py", *q],
        "tradeoffs": ["bench_tradeoffs.py", *q],
        "agreement": ["bench_warp_agreement.py", *agreement],
        "flexcomp": ["bench_flexcomp.py", *q, *job],
        "pyelastica": ["bench_pyelastica.py", *q, *job],
    }
    if compare_ref is not None:
        cmp = ["--steps", "60", "--rounds", "1", "--ids", "SECR-Grasp-v0"] if quick else []
        commands[COMPARE] = ["compare_ref.py", "--ref", compare_ref, *cmp]
    return commands


def run_section(name: str, argv: list[str], timeout_s: float) -> dict[str, Any]:
    """Run one benchmark script with ``--json``; its record, or why it failed."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    with tempfile.TemporaryDirectory(prefix=f"bench_{name}_") as tmp:
        out_json = Path(tmp) / f"{name}.json"
        cmd = [sys.executable, str(HERE / argv[0]), *argv[1:], "--json", str(out_json)]
        print(f"== {name}: {' '.join(cmd[1:])}", flush=True)
        t0 = time.perf_counter()
        try:
            # stdout streams live (progress of long sections); stderr is kept for the report.
            proc = subprocess.run(
                cmd, cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True, timeout=timeout_s
            )
        except subprocess.TimeoutExpired as exc:
            return {
                "status": f"failed: timed out after {timeout_s:.0f} s",
                "wall_s": time.perf_counter() - t0,
                "stderr_tail": _tail(exc.stderr),
            }
        wall = time.perf_counter() - t0
        rec: dict[str, Any] = {"command": cmd[1:-2], "wall_s": wall, "returncode": proc.returncode}
        if proc.returncode != 0 or not out_json.exists():
            rec["status"] = f"failed: exit code {proc.returncode}"
            rec["stderr_tail"] = _tail(proc.stderr)
            return rec
        rec["result"] = json.loads(out_json.read_text(encoding="utf-8"))
        inner = rec["result"].get("status") if isinstance(rec["result"], dict) else None
        rec["status"] = "skipped" if inner == "skipped" else "ok"
        if inner == "skipped":
            rec["reason"] = rec["result"].get("reason")
        return rec


def _tail(text: str | bytes | None, n: int = 3000) -> str:
    if text is None:
        return ""
    if isinstance(text, bytes):
        text = text.decode("utf-8", "replace")
    return text[-n:]


# --- report ---------------------------------------------------------------------------------


def _model_md(res: dict[str, Any]) -> str:
    import bench_model

    fields = {f for f in bench_model.Result.__dataclass_fields__}
    rows = [
        bench_model.Result(**{k: v for k, v in r.items() if k in fields}) for r in res["results"]
    ]
    text = (
        f"{res['sim_seconds']:g} s curl, best of {res['repeats']}, one thread.\n\n"
        + bench_model.results_table(rows)
    )
    if res.get("profile"):
        text += (
            f"\n\nWhere the time goes ({res['baseline']}, {res['profile']['source']}):\n\n"
            + bench_model.profile_table(res["profile"])
        )
    return text


def _envs_md(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| id | env steps/s | env overhead | x real time | SubprocVecEnv 2 workers steps/s |",
        "|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        sub = r.get("subproc2_steps_per_s")
        lines.append(
            f"| {r['id']} | {r['env_steps_per_s']:,.0f} | {100 * r['overhead']:.1f} % | "
            f"{r['x_real_time']:.1f} | {'-' if sub is None else f'{sub:,.0f}'} |"
        )
    return "\n".join(lines)


def _speed_md(res: dict[str, Any]) -> str:
    lines = [
        f"CPU time, best of {res['rounds']} rounds of {res['steps']} env steps; ratios against "
        "`levers off` (the full model with MuJoCo's automatic Jacobian) in the same run.",
        "",
        "| robot, task, load | case | env steps/s | x real time | ratio |",
        "|---|---|---:|---:|---:|",
    ]
    for key, rows in res["results"].items():
        for case, r in rows.items():
            lines.append(
                f"| {key} | {case} | {r['steps_per_s']:,.0f} | {r['x_real_time']:.1f} | "
                f"{r['ratio']:.2f} |"
            )
    return "\n".join(lines)


def _vector_md(res: dict[str, Any]) -> str:
    rates = res["steps_per_s"]
    ks = sorted({k for row in rates.values() for k in row}, key=int)
    lines = [
        f"{res['env']}, {res['cpu_count']} cores, env steps/s summed over worlds:",
        "",
        "| mode | " + " | ".join(f"K={k}" for k in ks) + " |",
        "|---|" + "---:|" * len(ks),
    ]
    for mode, row in rates.items():
        cells = [row.get(k) for k in ks]
        lines.append(
            f"| {mode} | "
            + " | ".join(f"{c:,.0f}" if isinstance(c, float) else "-" for c in cells)
            + " |"
        )
    return "\n".join(lines)


def _tradeoffs_md(res: dict[str, Any]) -> str:
    import bench_tradeoffs

    return bench_tradeoffs.to_markdown(res)


def _agreement_md(res: dict[str, Any]) -> str:
    return "```json\n" + json.dumps(res, indent=1)[:3000] + "\n```"


def _compare_md(res: dict[str, Any]) -> str:
    lines = [
        f"This checkout ({res['this_commit'][:9]}) against `{res['ref']}` "
        f"({res['ref_commit'][:9]}), best of {res['rounds']} rounds of {res['steps']} steps, "
        "thread CPU time, interleaved:",
        "",
        "| id | this steps/s | ref steps/s | ratio |",
        "|---|---:|---:|---:|",
    ]
    for env_id, r in res["rows"].items():
        ref_id = r.get("ref_id", env_id)
        label = env_id if ref_id == env_id else f"{env_id} (ref: {ref_id})"
        lines.append(
            f"| {label} | {r['this_steps_per_s']:,.0f} | {r['ref_steps_per_s']:,.0f} | "
            f"{r['ratio']:.2f} |"
        )
    return "\n".join(lines)


def summary(sections: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The targets of issue 6, from the sections' numbers (None where a section is missing)."""
    out: dict[str, Any] = {}
    model = sections.get("model", {}).get("result")
    if model:
        base = next((r for r in model["results"] if r["label"] == model["baseline"]), None)
        if base:
            out["secr_curl_realtime_factor"] = base["realtime_factor"]
            out["secr_curl_steps_per_s"] = base["steps_per_s"]
            out["secr_curl_steps_per_cpu_s"] = base["cpu_steps_per_s"]
    for name, target in (("pyelastica", TARGET_VS_PYELASTICA), ("flexcomp", TARGET_VS_FLEXCOMP)):
        res = sections.get(name, {}).get("result")
        if not res or res.get("status") == "skipped" or "speedup_wall" not in res:
            out[f"vs_{name}"] = None
            continue
        # Against the flex rod the headline ratio uses the flex's time inside mj_step only: its
        # tendon forces are Python code of ours (bench_flexcomp.FlexTendon), not MuJoCo's.
        speedup = res.get("speedup_wall_vs_mj_step_only", res["speedup_wall"])
        cpu_speedup = res.get("speedup_cpu_vs_mj_step_only", res.get("speedup_cpu"))
        out[f"vs_{name}"] = {
            "speedup_wall": speedup,
            "speedup_wall_incl_python": res["speedup_wall"],
            "speedup_cpu": cpu_speedup,
            "target": target,
            # Conservative: the target counts as met only if wall and CPU time both meet it.
            "meets_target": bool(
                speedup >= target and (res.get("speedup_cpu") is None or cpu_speedup >= target)
            ),
            "tip_distance_mm": None
            if res.get("tip_distance_m") is None
            else 1e3 * res["tip_distance_m"],
        }
    return out


def markdown(record: dict[str, Any]) -> str:
    """The whole report."""
    import bench_flexcomp
    import bench_pyelastica
    import bench_scaling

    env = record["environment"]
    lines = [
        "# secr-env benchmarks",
        "",
        f"{'Quick smoke run' if record['quick'] else 'Full run'}, {env['time']}: MuJoCo "
        f"{env['mujoco']}, Python {env['python']}, numpy {env['numpy']}, {env['cpu']} "
        f"({env['cpu_count']} CPUs). Total {record['total_wall_s']:.0f} s.",
        "",
        "## Summary",
        "",
    ]
    s = record["summary"]
    if s.get("secr_curl_realtime_factor") is not None:
        lines.append(
            f"* SECR preset, 5 s curl: {s['secr_curl_steps_per_s']:,.0f} steps/s, "
            f"{s['secr_curl_realtime_factor']:.1f}x real time "
            f"({s['secr_curl_steps_per_cpu_s']:,.0f} steps per CPU second: on a loaded machine "
            "the CPU-time figures are the steadier ones)."
        )
    for name, label in (("pyelastica", "PyElastica Cosserat rod"), ("flexcomp", "flexcomp rod")):
        v = s.get(f"vs_{name}")
        sec = record["sections"].get(name, {})
        if v is None:
            why = sec.get("reason") or sec.get("status", "not run")
            lines.append(f"* Ours vs {label}: not measured ({why}).")
            continue
        verdict = "meets" if v["meets_target"] else "misses (in wall or CPU time)"
        tip = "" if v["tip_distance_mm"] is None else f", tips {v['tip_distance_mm']:.1f} mm apart"
        cpu = "" if v["speedup_cpu"] is None else f" ({v['speedup_cpu']:.1f}x in CPU time)"
        job_s = record["sections"][name]["result"].get("sim_s")
        lines.append(
            f"* Ours vs {label}, same {job_s:g} s tendon job: {v['speedup_wall']:.1f}x "
            f"faster{cpu}; "
            f"{verdict} the {v['target']:g}x target{tip}."
        )
    builders = {
        "model": ("Model steps per second (bench_model.py)", _model_md),
        "envs": ("Environments (bench_envs.py)", _envs_md),
        "flexcomp": ("Ours vs MuJoCo flexcomp rod (bench_flexcomp.py)", bench_flexcomp.table),
        "pyelastica": ("Ours vs PyElastica (bench_pyelastica.py)", bench_pyelastica.table),
        "speed": ("Speed levers and the fast model (bench_speed.py)", _speed_md),
        "vector": ("Batched vector env (bench_vector.py)", _vector_md),
        "tradeoffs": ("Speed and accuracy trade-offs (bench_tradeoffs.py)", _tradeoffs_md),
        "agreement": ("Warp against C MuJoCo (bench_warp_agreement.py)", _agreement_md),
        COMPARE: ("Against another git ref (compare_ref.py)", _compare_md),
    }
    for name in (*SECTIONS, COMPARE):
        sec = record["sections"].get(name)
        if sec is None:
            continue
        if name == "scaling" and sec.get("result"):
            titles = {
                "disks": "Cost vs number of disks",
                "workers": "1 and 2 workers per environment",
                "parallel": "Cost vs number of parallel environments",
                "memory": "Memory per environment",
            }
            for key, table in bench_scaling.tables(sec["result"]).items():
                lines += ["", f"## {titles[key]} (bench_scaling.py)", "", table]
            continue
        title, build = builders.get(name, (name, None))
        lines += ["", f"## {title}", ""]
        if sec.get("result") is not None and sec["status"] in ("ok", "skipped") and build:
            if sec["status"] == "skipped":
                lines.append(f"Skipped: {sec.get('reason')}")
            else:
                lines.append(build(sec["result"]))
        else:
            lines.append(f"{sec['status']}.")
            if sec.get("stderr_tail"):
                lines += ["", "```", sec["stderr_tail"][-1500:], "```"]
    return "\n".join(lines) + "\n"


def _finite_or_none(obj: Any) -> Any:
    # JSON has no NaN/inf: write them as null so that every reader can load the record.
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite_or_none(v) for v in obj]
    return obj


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", required=True, help="directory for benchmarks.md/.json")
    parser.add_argument("--quick", action="store_true", help="smoke run, under two minutes")
    parser.add_argument("--only", nargs="+", choices=SECTIONS, help="run only these sections")
    parser.add_argument("--sim-s", type=float, default=None, help="tendon job length, s")
    parser.add_argument(
        "--compare",
        metavar="REF",
        default=None,
        help="also run compare_ref.py: env steps/s of this checkout against git ref REF",
    )
    parser.add_argument(
        "--timeout-s", type=float, default=None, help="per section (default 600 quick, 7200)"
    )
    args = parser.parse_args(argv)
    from bench_model import environment

    from secr_env._io import write_text_atomic

    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    timeout = args.timeout_s or (600.0 if args.quick else 7200.0)
    commands = _commands(args.quick, args.sim_s, args.compare)
    t0 = time.perf_counter()
    sections: dict[str, dict[str, Any]] = {}
    names = list(args.only or SECTIONS) + ([COMPARE] if args.compare else [])
    for name in names:
        sections[name] = run_section(name, commands[name], timeout)
        print(f"   -> {name}: {sections[name]['status']} ({sections[name]['wall_s']:.1f} s)")
    record = {
        "environment": environment(),
        "quick": args.quick,
        "argv": sys.argv[1:] if argv is None else argv,
        "sections": sections,
        "total_wall_s": time.perf_counter() - t0,
    }
    record["summary"] = summary(sections)
    record = _finite_or_none(record)
    md = markdown(record)
    write_text_atomic(out_dir / "benchmarks.json", json.dumps(record, indent=2) + "\n")
    write_text_atomic(out_dir / "benchmarks.md", md)
    print(f"\nwrote {out_dir / 'benchmarks.md'} and {out_dir / 'benchmarks.json'}")
    failed = [n for n, s in sections.items() if s["status"].startswith("failed")]
    if failed:
        print(f"failed sections: {failed}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
