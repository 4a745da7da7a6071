"""The MuJoCo Warp backend on a GPU: env steps/s for 1k-16k worlds and agreement with C.

One command on an NVIDIA machine (``pip install -e ".[warp]"``, a CUDA driver)::

    PYTHONPATH=. python benchmarks/bench_gpu.py --json gpu.json

For each id (default: the full grasp env and the fast model's, both with ``multiccd=False``,
the setting in which Warp agrees with C MuJoCo in contact) it runs
:mod:`bench_vector` (``single`` and ``warp`` at each ``--ks``, best of ``--rounds`` rounds of
``--steps`` vector steps; env steps/s summed over worlds, and the ratio to one C MuJoCo env in
one process) and :mod:`bench_warp_agreement` (teacher-forced grasp, box, one step's error of
Warp against C MuJoCo). ``--device cpu --ks 2`` runs the same code on Warp's CPU device (the
tests do that); nothing here needs a GPU to import.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import bench_vector  # noqa: E402
import bench_warp_agreement  # noqa: E402

from secr_env._io import write_text_atomic  # noqa: E402

DEFAULT_IDS = ("SECR-Grasp-v0", "SECRPlanar-Grasp-v0")


def run(
    ids: list[str], ks: list[int], device: str, steps: int, rounds: int, agreement_steps: int
) -> dict[str, Any]:
    """Speed and agreement of every id; the record that ``--json`` writes."""
    record: dict[str, Any] = {"device": device, "ks": ks, "ids": {}}
    with tempfile.TemporaryDirectory(prefix="secr_gpu_") as tmp:
        for env_id in ids:
            speed_json = Path(tmp) / "speed.json"
            bench_vector.main(
                [
                    "--env",
                    env_id,
                    "--env-kwargs",
                    json.dumps({"multiccd": False}),
                    "--modes",
                    "single,warp",
                    "--ks",
                    ",".join(str(k) for k in ks),
                    "--warp-device",
                    device,
                    "--steps",
                    str(steps),
                    "--rounds",
                    str(rounds),
                    "--json",
                    str(speed_json),
                ]
            )
            speed = json.loads(speed_json.read_text(encoding="utf-8"))["steps_per_s"]
            single = speed["single"]["1"]
            warp = {k: v for k, v in speed["warp"].items()}
            agree_json = Path(tmp) / "agreement.json"
            start = 120
            bench_warp_agreement.main(
                [
                    "--env",
                    env_id,
                    "--objects",
                    "box",
                    "--multiccd",
                    "false",
                    "--device",
                    device,
                    "--start-step",
                    str(start),
                    "--end-step",
                    str(start + agreement_steps),
                    "--json",
                    str(agree_json),
                ]
            )
            (cell,) = json.loads(agree_json.read_text(encoding="utf-8"))["cells"]
            record["ids"][env_id] = {
                "single_env_steps_per_s": single,
                "warp_env_steps_per_s": warp,
                "warp_vs_single": {
                    k: (v / single if isinstance(v, float) else v) for k, v in warp.items()
                },
                "agreement_tip_err_m_max": cell["tip_err_m_max_all_rows"],
                "agreement": cell,
            }
    return record


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ids", nargs="+", default=list(DEFAULT_IDS))
    p.add_argument("--ks", default="1024,4096,16384", help="comma-separated numbers of worlds")
    p.add_argument("--device", default="cuda:0", help="Warp device (cuda:0; cpu for a test)")
    p.add_argument("--steps", type=int, default=50, help="vector steps per round")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--agreement-steps", type=int, default=40, help="compared control steps")
    p.add_argument("--json", default=None, help="write the record here (atomically)")
    args = p.parse_args(argv)
    ks = [int(k) for k in args.ks.split(",")]
    record = run(args.ids, ks, args.device, args.steps, args.rounds, args.agreement_steps)
    print(f"\nMuJoCo Warp on {args.device}: env steps/s (x one C MuJoCo env)")
    for env_id, r in record["ids"].items():
        cells = ", ".join(
            f"K={k}: {v:,.0f} ({r['warp_vs_single'][k]:.1f}x)"
            if isinstance(v, float)
            else f"K={k}: {v}"
            for k, v in r["warp_env_steps_per_s"].items()
        )
        print(f"  {env_id}: one env {r['single_env_steps_per_s']:,.0f}; {cells}")
        print(f"    tip error against C MuJoCo, one step: {r['agreement_tip_err_m_max']:.2e} m")
    if args.json:
        write_text_atomic(args.json, json.dumps(record, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
