"""How closely the warp backend follows C MuJoCo in contact, per object and multiccd setting.

Teacher-forced along scripted grasp episodes (:mod:`secr_env.analysis.backend_agreement`): each
control step starts MuJoCo Warp from C MuJoCo's exact state, so the numbers are one step's
error, not an episode's chaotic drift. Run it after upgrading mujoco-warp to see whether its
cylinder multi-contact now agrees with C (then ``multiccd=True`` rows approach the others)::

    python benchmarks/bench_warp_agreement.py --device cpu --json agreement.json

Each (object, multiccd) cell takes about 45 s on Warp's CPU device on 2 cores.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
import warnings
from collections.abc import Iterator
from typing import Any

from secr_env._io import write_text_atomic


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env", default="SECR-Grasp-v0")
    p.add_argument("--objects", default="cylinder,box,duster,mouse")
    p.add_argument("--multiccd", default="true,false", help="comma-separated true/false")
    p.add_argument("--worlds", type=int, default=2)
    p.add_argument("--seed", type=int, default=20)
    p.add_argument("--start-step", type=int, default=80, help="first compared control step")
    p.add_argument("--end-step", type=int, default=250, help="one past the last")
    p.add_argument("--device", default="cpu", help="Warp device: cpu, cuda:0")
    p.add_argument("--json", default=None, help="write the results here")
    args = p.parse_args(argv)
    settings = []
    for word in args.multiccd.split(","):
        if word.strip().lower() not in ("true", "false"):
            p.error(f"invalid --multiccd value {word!r}: allowed true or false")
        settings.append(word.strip().lower() == "true")

    import mujoco
    import mujoco_warp
    import warp as wp

    from secr_env.analysis.backend_agreement import measure_agreement

    wp.config.quiet = True
    results: dict[str, Any] = {
        "env": args.env,
        "mujoco": mujoco.__version__,
        "mujoco_warp": getattr(mujoco_warp, "__version__", "?"),
        "device": args.device,
        "steps": [args.start_step, args.end_step],
        "cells": [],
    }
    print(
        f"{args.env}, Warp device {args.device}, worlds {args.worlds}, steps "
        f"{args.start_step}-{args.end_step}; errors (m) over the rows in contact where both "
        "found the same number of contacts, * over all rows; 'other n': rows whose contact "
        "counts differ"
    )
    print(
        f"{'object':>9} {'multiccd':>8} {'rows':>5} {'other n':>7} {'tip med':>9} "
        f"{'tip p95':>9} {'tip max':>9} {'obj max':>9} {'tip med*':>9} {'tip max*':>9}"
    )
    for obj in args.objects.split(","):
        for multiccd in settings:
            t0 = time.perf_counter()
            with _no_multiccd_warning():
                rep = measure_agreement(
                    args.env,
                    backend="warp",
                    num_envs=args.worlds,
                    seed=args.seed,
                    start_step=args.start_step,
                    end_step=args.end_step,
                    backend_options={"device": args.device},
                    object=obj,
                    multiccd=multiccd,
                )
            s = rep.summary()
            s.update(object=obj, multiccd=multiccd, wall_s=time.perf_counter() - t0)
            results["cells"].append(s)
            print(
                f"{obj:>9} {str(multiccd):>8} {s['rows']:>5} "
                f"{s['rows_contact_count_differs']:>7} {s.get('tip_err_m_median', 0):>9.1e} "
                f"{s.get('tip_err_m_p95', 0):>9.1e} {s.get('tip_err_m_max', 0):>9.1e} "
                f"{s.get('object_err_m_max', 0):>9.1e} {s['tip_err_m_median_all_rows']:>9.1e} "
                f"{s['tip_err_m_max_all_rows']:>9.1e}",
                flush=True,
            )
    if args.json:
        write_text_atomic(args.json, json.dumps(results, indent=2))
    return 0


@contextlib.contextmanager
def _no_multiccd_warning() -> Iterator[None]:
    """The backend's multiccd warning is what this script measures; do not repeat it."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="backend='warp' with multiccd on")
        yield


if __name__ == "__main__":
    sys.exit(main())
