"""What a command step and command noise do to the bending tendon, with and without the lags.

Free SECR arm (uniform law, no object) at the box grasp's bend level 0.2, settled for 3 s;
then, every physics step (2 ms):

* ``step``: one command step of +0.05 (normalised; 0.09 rad of servo angle), 0.5 s;
* ``noise``: per-control-step Gaussian noise of std 0.03 on the bend command, 1.5 s.

Printed per servo model: tension mean / max, slack fraction, tip acceleration RMS. ``ideal``
is ``servo_time_constant_s=0`` (the set-point steps into the tendon spring), ``servo`` the
default two-pole servo. ``--figure PATH`` plots tension against time for both.

Run: ``PYTHONPATH=. python benchmarks/servo_response.py --figure docs/figures/servo_tension.png``
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

from secr_env._io import atomic_path, write_text_atomic
from secr_env.model import preset
from secr_env.sim.simulation import Simulation

MODELS = {"ideal": {"servo_time_constant_s": 0.0, "servo_motor_time_constant_s": 0.0}, "servo": {}}
LEVEL = np.array([0.2, -1.0, -1.0])


def _run(overrides: dict, commands: list[np.ndarray]) -> np.ndarray:
    """(time, tension, tip x, y, z) after every physics step of the control steps ``commands``."""
    sim = Simulation(preset("secr", stiffness_law="uniform", **overrides))
    for _ in range(150):
        sim.step(sim.action_to_angle(LEVEL))
    t0 = sim.data.time
    rows = []
    for a in commands:
        sim.setpoint_rad = sim.next_setpoint(sim.action_to_angle(np.clip(a, -1.0, 1.0)))
        sim.idx.write_servo_ctrl(sim.data.ctrl, sim.setpoint_rad)
        for _ in range(sim.frame_skip):
            mujoco.mj_step(sim.model, sim.data)
            rows.append(
                np.r_[
                    sim.data.time - t0,
                    sim.idx.tendon_tensions(sim.data)[0],
                    sim.idx.tip_pos(sim.data),
                ]
            )
    return np.array(rows)


def _metrics(rows: np.ndarray, dt: float) -> dict[str, float]:
    acc = np.linalg.norm(np.diff(rows[:, 2:], 2, axis=0), axis=1) / dt**2
    return {
        "tension_mean_n": float(rows[:, 1].mean()),
        "tension_max_n": float(rows[:, 1].max()),
        "slack_fraction": float(np.mean(rows[:, 1] <= 0.0)),
        "tip_acc_rms_m_s2": float(np.sqrt(np.mean(acc**2))),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--figure", default=None, help="write the tension plot here (PNG)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    rng = np.random.default_rng([12345, 0])
    noise = [LEVEL + [rng.normal(0.0, 0.03), 0.0, 0.0] for _ in range(75)]
    step = [LEVEL + [0.05, 0.0, 0.0]] * 25
    dt = preset("secr").timestep_s
    runs = {
        (m, c): _run(o, cmds)
        for m, o in MODELS.items()
        for c, cmds in (("step", step), ("noise", noise))
    }
    out = {f"{m}/{c}": _metrics(r, dt) for (m, c), r in runs.items()}
    for key, v in out.items():
        print(
            f"{key:12s} tension mean {v['tension_mean_n']:6.2f} N  max {v['tension_max_n']:6.2f} N"
            f"  slack {100 * v['slack_fraction']:5.1f} %"
            f"  tip acc RMS {v['tip_acc_rms_m_s2']:7.2f} m/s^2"
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(out, indent=1))
    if args.figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
        for ax, cond, title in zip(
            axes, ("step", "noise"), ("command step +0.05", "noise std 0.03"), strict=True
        ):
            for m in ("ideal", "servo"):
                r = runs[(m, cond)]
                label = "ideal servo" if m == "ideal" else "two-pole servo"
                ax.plot(r[:, 0], r[:, 1], lw=1, label=label)
            ax.set_title(f"SECR bend tendon, {title}")
            ax.set_xlabel("time (s)")
            ax.set_ylabel("tension (N)")
            ax.legend()
        with atomic_path(args.figure) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
