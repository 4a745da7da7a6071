"""The common job of the simulator comparison: curl the SECR backbone under a tendon pull.

Every model in the comparison (ours, PyElastica's Cosserat rod in ``bench_pyelastica.py``,
MuJoCo's native 1D flex rod in ``bench_flexcomp.py``) runs the same job:

* the SECR preset (``preset("secr")``), hanging tip down from the mount of
  ``xml_templates/scene.xml`` (base face at ``MOUNT_POS_M``, axis along -z), gravity on;
* one tendon, the bending tendon, at the preset's tendon offsets (17.6 mm at the base disk,
  x k per disk), azimuth 0 (towards +x), routed through a hole at every disk centre and
  anchored at the tip disk;
* **force control**: the tendon tension ramps linearly from 0 to ``tension_n`` over
  ``RAMP_S`` = 2.5 s and holds until ``SIM_S`` = 5 s.

Why force control and why 0.3 N: our servo is a stiff position loop, and the other two models
have no servo. A tension is the one load all three can take exactly. The servo of the standard
benchmark curl (bench_model.py, full command) holds 6.2 N, but that tension closes every notch
of our robot (405 deg of curl against its joint limits), and neither a Cosserat rod nor a flex
rod has notch limits: at 6.2 N they coil into a knot at the tip (curvature ~ T e / EI grows as
1 / r^3 along the taper), which is no longer the same mechanics. ``DEFAULT_TENSION_N`` = 0.3 N
is the largest round tension at which no notch of our robot is closed at the end of the job
(``notch_use`` in the result reports how close each joint is), so all models solve the same
elastic problem: a tip-first curl of a tapered backbone under its own weight.

Our model under force control: the bending servo of the generated model is turned into a
tension motor (gain 1, no bias, gear -1 on the bending tendon, so ``ctrl`` is the tension in N),
everything else as generated. The timing loop is the one of ``bench_model.run_curl``: one
``mujoco.mj_step`` per Python call, best of N, ``perf_counter`` and ``thread_time``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from secr_env.model import names as nm
from secr_env.model import preset
from secr_env.model.generator import build_scene_spec, joint_properties
from secr_env.model.params import RobotParams
from secr_env.sim.robot import RobotIndex

SIM_S = 5.0
"""Simulated duration of the job, s."""
RAMP_S = 2.5
"""Tension ramp duration, s (then hold)."""
DEFAULT_TENSION_N = 0.3
"""Tendon tension held after the ramp, N (see the module docstring for the choice)."""
MOUNT_POS_M = np.array([0.0, 0.0, 0.46])
"""World position of the robot's base face (the mount origin of scene.xml), m."""
GRAVITY_M_S2 = 9.81


def tension_at(t: float | np.ndarray, tension_n: float) -> float | np.ndarray:
    """Tendon tension at time ``t`` (s): linear ramp over ``RAMP_S``, then hold, N."""
    return tension_n * np.minimum(np.asarray(t, dtype=float) / RAMP_S, 1.0)


def job_params(variant: str = "secr") -> RobotParams:
    """Robot parameters of the job (the preset as shipped)."""
    return preset(variant)


@dataclass
class JobResult:
    """Outcome of one model on the job (SI units; positions in the world frame)."""

    model: str
    status: str = "ok"
    dt_s: float | None = None
    steps: int | None = None
    n_dof: int | None = None
    best_wall_s: float | None = None
    all_wall_s: list[float] = field(default_factory=list)
    best_cpu_s: float | None = None
    steps_per_s: float | None = None
    realtime_factor: float | None = None
    tip_pos_m: list[float] | None = None
    tip_path_m: list[list[float]] = field(default_factory=list)
    """Tip position every 0.5 s of simulated time, m, shape (10, 3) for the 5 s job."""
    sim_s: float = SIM_S
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def force_controlled_model(p: RobotParams) -> mujoco.MjModel:
    """Our robot in the scene with the bending servo replaced by a tension motor (ctrl in N)."""
    spec = build_scene_spec(p)
    act = spec.actuator(nm.ACTUATORS[0])
    act.dyntype = mujoco.mjtDyn.mjDYN_NONE  # the tension acts at once, no servo lag
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm[0] = 1.0
    act.biastype = mujoco.mjtBias.mjBIAS_NONE
    act.biasprm[:3] = [0.0, 0.0, 0.0]
    act.gear[0] = -1.0  # a positive tension shortens the tendon
    # The servo's second pole shares the tendon (and its force clamp): silence it, or its
    # negative-weight position loop cancels the tension (the job then did not bend at all).
    pole2 = spec.actuator(nm.SERVO_POLE2_ACTUATORS[0])
    pole2.dyntype = mujoco.mjtDyn.mjDYN_NONE
    pole2.gainprm[0] = 0.0
    # The tendon's stall clamp is in servo N.m; the motor's force is the tension in N.
    spec.tendon(nm.TENDONS[0]).actfrcrange = [0.0, p.max_tendon_tension_n()]
    act.ctrlrange = [0.0, p.max_tendon_tension_n()]
    act.forcerange = [0.0, p.max_tendon_tension_n()]
    return spec.compile()


def _tip_samples(n_steps: int, dt: float) -> set[int]:
    # Step indices after which the tip is sampled: every 0.5 s of simulated time.
    return {round(k * 0.5 / dt) - 1 for k in range(1, round(n_steps * dt / 0.5) + 1)}


def run_ours(
    tension_n: float = DEFAULT_TENSION_N,
    repeats: int = 3,
    sim_s: float = SIM_S,
    variant: str = "secr",
) -> JobResult:
    """Our rigid-link model on the job: best of ``repeats`` timed runs from the home state.

    ``sim_s`` (s) shortens the job for smoke runs (the ramp stays 2.5 s long). ``variant``:
    the preset (``"secr_planar"``: the fast model, which bends in the job's plane too).
    """
    p = job_params(variant)
    model = force_controlled_model(p)
    data = mujoco.MjData(model)
    dt = float(model.opt.timestep)
    n_steps = round(sim_s / dt)
    ctrl = tension_at(np.arange(n_steps) * dt, tension_n)
    label = "ours (rigid-link MuJoCo surrogate)" if variant == "secr" else f"ours ({variant})"
    res = JobResult(model=label, dt_s=dt, steps=n_steps, sim_s=n_steps * dt)
    res.n_dof = int(model.nv)
    idx = RobotIndex.from_model(model, p)
    bend = [idx.actuator[0], idx.actuator_pole2[0]]
    samples = _tip_samples(n_steps, dt)
    step = mujoco.mj_step
    for rep in range(repeats + 1):  # the first pass warms caches up and is not timed
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_forward(model, data)
        path = []
        c0, t0 = time.thread_time(), time.perf_counter()
        if rep == repeats:  # last pass: record the tip path (outside the timed passes)
            for i, u in enumerate(ctrl):
                data.ctrl[bend] = u
                step(model, data)
                if i in samples:
                    path.append(idx.tip_pos(data).tolist())
            res.tip_path_m = path
            break
        for u in ctrl:
            data.ctrl[bend] = u
            step(model, data)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        if rep > 0:
            res.all_wall_s.append(wall)
            res.best_cpu_s = cpu if res.best_cpu_s is None else min(res.best_cpu_s, cpu)
    if not res.all_wall_s:  # repeats == 0: time the recording pass instead
        res.all_wall_s.append(time.perf_counter() - t0)
    res.best_wall_s = min(res.all_wall_s)
    res.steps_per_s = n_steps / res.best_wall_s
    res.realtime_factor = n_steps * dt / res.best_wall_s
    res.tip_pos_m = idx.tip_pos(data).tolist()
    theta = idx.rolling_angles(data)[:, -1]  # about the bending axis, rad, per joint
    res.extra = {
        "tension_n": float(data.actuator_force[idx.actuator[0]]),
        "joint_angle_deg": np.degrees(theta).round(2).tolist(),
        "notch_use": (np.abs(theta) / p.notch_angle_rad).round(3).tolist(),
        "curl_deg": math.degrees(float(np.sum(theta))),
        "finite": bool(np.all(np.isfinite(data.qpos))),
    }
    return res


def equivalent_bending_stiffness(p: RobotParams) -> tuple[np.ndarray, np.ndarray]:
    """Bending stiffness EI of a continuous rod equivalent to our notched joints.

    A joint of rotational stiffness ``K`` (N.m/rad) every ``d`` metres (its centre distance)
    bends like a rod of ``EI = K d`` (N.m^2). Returns ``(s, EI)``: the arc length of each
    joint's contact point from the base face (m) and its equivalent EI, shape (n_joints,).
    """
    jp = joint_properties(p)
    r = np.array(p.rolling_radii_m())
    s_contact = np.cumsum(2.0 * r)[:-1]
    return s_contact, jp.bend_stiffness_nm_rad * np.array(p.center_distances_m())


def taper(p: RobotParams, s: np.ndarray) -> np.ndarray:
    """Continuous scale factor of the taper at arc length ``s`` (m) from the base face.

    Disk n spans 2 r_0 k^n along the axis, so the index at ``s`` solves
    ``2 r_0 (1 - k^x) / (1 - k) = s``, and the scale ``k^x = 1 - s (1 - k) / (2 r_0)`` is linear
    in ``s``: the geometric disk taper is a cone. For k = 1 the scale is 1.
    """
    if p.k == 1.0:
        return np.ones_like(np.asarray(s, dtype=float))
    return 1.0 - np.asarray(s, dtype=float) * (1.0 - p.k) / (2.0 * p.rolling_radius_m)


def equivalent_rod(p: RobotParams) -> dict[str, Any]:
    """Cross-section data of the continuous rod that stands for our backbone (SI units).

    * outer radius a(s) = a_0 x taper(s) (a cone through the disks' outer radii);
    * linear density: our disks' mass per length, ``rho solid_fraction pi (a^2 - b^2)`` with the
      lumen b, expressed as an effective density of a solid section of radius a(s);
    * bending stiffness: the equivalent EI of the notched joints, ``EI(s) = c a(s)^4`` with c
      fitted to the joints (for the ``material`` law the ratio is constant along the chain);
      as an effective Young's modulus of a solid section, ``E_bend = 4 c / pi``;
    * axial and shear stiffness: the printed TPU (``E``, ``nu`` of the preset) over the solid
      wall area, so the backbone is nearly inextensible as in our model.
    """
    s_j, ei_j = equivalent_bending_stiffness(p)
    a_j = p.outer_radius_m * taper(p, s_j)
    c = ei_j / a_j**4
    lum = p.lumen_radius_m / p.outer_radius_m
    rho_eff = p.density_kg_m3 * p.solid_fraction * (1.0 - lum**2)
    return {
        "length_m": p.length_m(),
        "outer_radius_base_m": p.outer_radius_m,
        "outer_radius_tip_m": float(p.outer_radius_m * taper(p, np.array(p.length_m()))),
        "effective_density_kg_m3": rho_eff,
        "bend_modulus_pa": float(4.0 * np.mean(c) / math.pi),
        "bend_modulus_spread": float(np.ptp(c) / np.mean(c)),
        "axial_modulus_pa": p.youngs_modulus_pa * p.solid_fraction * (1.0 - lum**2),
        "poisson_ratio": p.poisson_ratio,
        "ei_joints_nm2": ei_j.tolist(),
        "s_joints_m": s_j.tolist(),
    }


def disk_center_arclength(p: RobotParams) -> np.ndarray:
    """Arc length of every disk centre from the base face, m, shape (n_disks,)."""
    r = np.array(p.rolling_radii_m())
    return np.cumsum(2.0 * r) - r


def dt_sweep_table(sweep: list[dict], label: str) -> list[str]:
    """Markdown rows of a step-size sweep (``dt_s``, ``status``, ``tip_pos_m`` (m),
    ``tip_change_vs_2dt_m`` (m), ``steps``, ``wall_s``); ``label`` names the dt column."""
    lines = [
        "",
        f"| {label} dt | status | tip x, y, z (mm) | change vs 2 dt (mm) | steps/s |",
        "|---:|---|---|---:|---:|",
    ]
    for s in sweep:
        tip = "-" if s["tip_pos_m"] is None else ", ".join(f"{1e3 * v:.2f}" for v in s["tip_pos_m"])
        ch = s.get("tip_change_vs_2dt_m")
        ch_s = "-" if ch is None else f"{1e3 * ch:.3f}"
        lines.append(
            f"| {s['dt_s']:.3g} | {s['status']} | {tip} | {ch_s} | "
            f"{s['steps'] / s['wall_s']:,.0f} |"
        )
    return lines


def model_rows_table(rows: list[dict | None]) -> list[str]:
    """Markdown rows, one per model result (``model``, ``dt_s``, ``steps``, ``best_wall_s``,
    ``steps_per_s``, ``realtime_factor``, ``tip_pos_m`` in m); None entries are skipped."""
    lines = [
        "| model | dt | steps | wall s | steps/s | x real time | tip x, y, z (mm) |",
        "|---|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        if r is None:
            continue
        tip = "-" if r["tip_pos_m"] is None else ", ".join(f"{1e3 * v:.1f}" for v in r["tip_pos_m"])
        lines.append(
            f"| {r['model']} | {r['dt_s']:.3g} | {r['steps']} | {r['best_wall_s']:.2f} | "
            f"{r['steps_per_s']:,.0f} | {r['realtime_factor']:.2f} | {tip} |"
        )
    return lines


def halve_until_converged(
    simulate: Callable[[float], dict[str, Any]],
    dt_start: float,
    max_halvings: int,
    tol_m: float,
) -> tuple[float | None, list[dict[str, Any]]]:
    """Step-size sweep: run ``simulate(dt)`` for ``dt_start, dt_start / 2, ...`` until two
    successive tips (``tip_pos_m``, m; None when unstable) agree within ``tol_m``.

    Returns the larger of the two agreeing steps (s), or None, and every run, each annotated
    with ``tip_change_vs_2dt_m`` (m) where the previous run has a tip.
    """
    sweep: list[dict[str, Any]] = []
    dt = dt_start
    for _ in range(max_halvings + 1):
        run = simulate(dt)
        sweep.append(run)
        print(
            f"    dt = {dt:.3g} s: {run['status']}, tip {run['tip_pos_m']}, "
            f"{run['steps'] / run['wall_s']:,.0f} steps/s",
            flush=True,
        )
        if len(sweep) >= 2:
            a, b = sweep[-2], sweep[-1]
            if a["tip_pos_m"] is not None and b["tip_pos_m"] is not None:
                diff = float(np.linalg.norm(np.subtract(a["tip_pos_m"], b["tip_pos_m"])))
                b["tip_change_vs_2dt_m"] = diff
                if diff < tol_m:
                    return a["dt_s"], sweep
        dt *= 0.5
    return None, sweep
