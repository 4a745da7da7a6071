"""Human- and machine-readable summary of a generated robot (SI units)."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from secr_env.model import names as nm
from secr_env.model.generator import joint_properties, servo_properties
from secr_env.model.params import RobotParams


def robot_body_ids(model: mujoco.MjModel) -> list[int]:
    """Ids of the robot's bodies (``robot_base`` and everything below it)."""
    root = model.body(nm.ROBOT_BASE).id
    ids = []
    for b in range(model.nbody):
        a = b
        while a not in (0, root):
            a = int(model.body_parentid[a])
        if a == root:
            ids.append(b)
    return ids


def summarize(p: RobotParams, model: mujoco.MjModel) -> dict[str, Any]:
    """Key numbers of the robot: counts, dimensions (m), mass (kg), servo limits."""
    jp = joint_properties(p)
    sp = servo_properties(p)
    hinge = mujoco.mjtJoint.mjJNT_HINGE
    slide = mujoco.mjtJoint.mjJNT_SLIDE
    bodies = robot_body_ids(model)
    r = p.rolling_radii_m()
    outer = p.outer_radii_m()
    e = p.tendon_offsets_m()
    return {
        "name": p.name,
        "n_disks": p.n_disks,
        "n_joints": p.n_joints,
        "k": p.k,
        "length_m": p.length_m(),
        "rolling_radius_m": {"base": r[0], "tip": r[-1]},
        "outer_radius_m": {"base": outer[0], "tip": outer[-1]},
        "lumen_radius_m": {"base": p.lumen_radii_m()[0], "tip": p.lumen_radii_m()[-1]},
        "tendon_offset_m": {"base": e[0], "tip": e[-1]},
        "rolling_axes": p.rolling_axes,
        "stiffness_law": p.stiffness_law,
        "joint_limit_rad": p.notch_angle_rad,
        "max_total_bend_rad": p.notch_angle_rad * p.n_joints,
        "max_contraction_m": float(np.sum(jp.max_contraction_m[: p.contraction_end_disk()])),
        "contraction_end_disk": p.contraction_end_disk(),
        "counts": {
            "bodies": len(bodies),
            "hinge_joints": int(np.sum(model.jnt_type == hinge)),
            "slide_joints": int(np.sum(model.jnt_type == slide)),
            "dof": int(model.nv),
            "rolling_equalities": int(model.neq),
            "tendons": int(model.ntendon),
            "actuators": int(model.nu),
            "sensors": int(model.nsensor),
        },
        "total_mass_kg": float(sum(model.body_mass[b] for b in bodies)),
        "servo": {
            "range_rad": dict(zip(nm.ACTUATORS, sp.range_rad, strict=True)),
            "max_tendon_tension_n": sp.max_tension_n,
            "pulley_radius_m": p.pulley_radius_m,
        },
        "joint_stiffness_nm_rad": {
            "base": float(jp.bend_stiffness_nm_rad[0]),
            "tip": float(jp.bend_stiffness_nm_rad[-1]),
        },
        "timestep_s": p.timestep_s,
    }


def format_summary(s: dict[str, Any]) -> str:
    """Plain-text table of :func:`summarize` output, lengths in mm for reading."""
    mm = 1000.0
    c = s["counts"]
    lines = [
        f"robot            {s['name']}  (k = {s['k']:g}, {s['n_disks']} disks, "
        f"{s['n_joints']} joints, {s['rolling_axes']} rolling axes)",
        f"length           {s['length_m'] * mm:.1f} mm",
        f"rolling radius   {s['rolling_radius_m']['base'] * mm:.2f} -> "
        f"{s['rolling_radius_m']['tip'] * mm:.2f} mm",
        f"outer radius     {s['outer_radius_m']['base'] * mm:.2f} -> "
        f"{s['outer_radius_m']['tip'] * mm:.2f} mm",
        f"lumen radius     {s['lumen_radius_m']['base'] * mm:.2f} -> "
        f"{s['lumen_radius_m']['tip'] * mm:.2f} mm",
        f"tendon offset    {s['tendon_offset_m']['base'] * mm:.2f} -> "
        f"{s['tendon_offset_m']['tip'] * mm:.2f} mm",
        f"joint limit      {np.degrees(s['joint_limit_rad']):.1f} deg per joint, "
        f"{np.degrees(s['max_total_bend_rad']):.0f} deg in all",
        f"max contraction  {s['max_contraction_m'] * mm:.2f} mm (to disk "
        f"{s['contraction_end_disk']})",
        f"joints           {c['hinge_joints']} hinges, {c['slide_joints']} slides, "
        f"{c['dof']} dof, {c['rolling_equalities']} rolling equalities",
        f"tendons/servos   {c['tendons']} / {c['actuators']}, max tension "
        f"{s['servo']['max_tendon_tension_n']:.0f} N",
        f"total mass       {s['total_mass_kg']:.4f} kg",
        f"stiffness law    {s['stiffness_law']} ({s['joint_stiffness_nm_rad']['base']:.3g} -> "
        f"{s['joint_stiffness_nm_rad']['tip']:.3g} N.m/rad)",
    ]
    return "\n".join(lines)
