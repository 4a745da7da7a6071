"""Our model against MuJoCo's native 1D flex rod (``flexcomp dim="1"``) of the same backbone.

MuJoCo 4.0 removed the ``mujoco.elasticity.cable`` plugin and the ``composite`` element (changelog
4.0.0, "superseded by 1D flexcomp with elasticity"); in MuJoCo 4.0.1 a ``flexcomp`` with
``dim="1"`` is a discrete elastic rod (DER: bending and torsion per interior vertex, one twist
hinge per edge, stretching held by ``<edge equality="true"/>``). It needs the ``discrete``
integrator (``implicit``/``implicitfast`` are not supported for rod elasticity).

The rod, the job and the comparison (``tendon_job.py``):

* **Geometry**: ``type="direct"`` points along -z from the mount, ``elements_per_disk`` (default 4)
  edges over each disk's span (so every disk centre is a vertex, as in the PyElastica rod);
  first edge clamped (``<pin id="0 1"/>``), like the rigid base of our robot.
* **Taper**: a flex has one ``radius``, so MJCF cannot taper it. We taper the physics after
  compiling: each interior vertex's bending and torsion stiffness in ``model.flex_bending``
  (``E I / (l0 + l1)``, ``G J / (l0 + l1)``) is scaled by ``(a(s) / a_ref)^4`` and each vertex
  body's mass set to the taper's ``rho_eff pi a(s)^2`` over its half edges. The collision and
  visual capsule keeps the mean outer radius (it touches nothing in this job).
* **Material**: as the Cosserat rod, the notched tube's equivalent bending modulus (22.1 kPa
  for the SECR), Poisson 0.48, and Rayleigh damping = our joints' damping time (0.2 s).
* **Tendon**: the flex's vertices are point masses with no material frame that a site could
  ride on, so a spatial tendon through sites cannot follow the cross-section. The tendon is
  applied as forces instead, the same discrete tendon as in the Cosserat rod: holes at the disk
  centres at the preset's offsets along the in-plane normal ``t x y`` (the job bends in the x-z
  plane), force ``T (u_out - u_in)`` per hole and ``-T u_in`` at the tip anchor, plus the couple
  ``(e n) x F`` as an equal and opposite force pair on the hole's vertex and the next one. The
  forces are set through ``data.xfrc_applied`` before every step, in numpy. That Python work is
  timed separately (``tendon_s``) so that the flex is also compared on ``mj_step`` alone.
* **Step size**: halve from our 2 ms until successive tip positions agree within 1 mm.

Run: ``PYTHONPATH=. python benchmarks/bench_flexcomp.py [--quick] [--json FILE]``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import tendon_job as job  # noqa: E402

CONVERGENCE_TOL_M = 1e-3
DT_START_S = 0.002
MAX_HALVINGS = 5
_Y = np.array([0.0, 1.0, 0.0])


def rod_xml(dt: float, elements_per_disk: int = 4) -> tuple[str, dict[str, Any]]:
    """MJCF of the flex rod hanging from the mount, and the layout needed to load it."""
    p = job.job_params()
    eq = job.equivalent_rod(p)
    r = np.array(p.rolling_radii_m())
    edges = np.concatenate([[0.0], np.cumsum(2.0 * r)])
    m = elements_per_disk
    s = np.concatenate(
        [np.linspace(edges[n], edges[n + 1], m + 1)[:-1] for n in range(p.n_disks)] + [edges[-1:]]
    )
    pts = job.MOUNT_POS_M[None, :] + s[:, None] * np.array([0.0, 0.0, -1.0])
    a = p.outer_radius_m * job.taper(p, s)
    a_ref = float(np.mean(a))
    n_pts = len(s)
    elements = " ".join(f"{i} {i + 1}" for i in range(n_pts - 1))
    point = " ".join(f"{v:.9g}" for v in pts.ravel())
    # Total mass as our disks' (the per-vertex split is set after compiling).
    mass = float(eq["effective_density_kg_m3"] * np.trapezoid(math.pi * a**2, s))
    xml = f"""<mujoco model="flex_rod">
  <option timestep="{dt:.9g}" integrator="discrete" solver="Newton"
          gravity="0 0 -{job.GRAVITY_M_S2}"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.05"/>
    <flexcomp name="rod" type="direct" dim="1" radius="{a_ref:.6g}" mass="{mass:.9g}"
              point="{point}" element="{elements}">
      <edge equality="true" solref="{2.0 * dt:.9g} 1" solimp="0.99 0.999 0.001 0.5 2"/>
      <elasticity young="{eq["bend_modulus_pa"]:.9g}" poisson="{p.poisson_ratio}"
                  damping="{p.damping_time_s}"/>
      <contact selfcollide="none"/>
      <pin id="0 1"/>
    </flexcomp>
  </worldbody>
</mujoco>"""
    layout = {"s": s, "a": a, "a_ref": a_ref, "mass": mass, "elements_per_disk": m}
    return xml, layout


def build(dt: float, elements_per_disk: int = 4) -> tuple[mujoco.MjModel, dict[str, Any]]:
    """Compile the flex rod and taper its stiffness and mass (see the module docstring)."""
    p = job.job_params()
    eq = job.equivalent_rod(p)
    xml, lay = rod_xml(dt, elements_per_disk)
    model = mujoco.MjModel.from_xml_string(xml)
    s, a, a_ref = lay["s"], lay["a"], lay["a_ref"]
    # flex_bending of a 1D flex (MuJoCo 4.0.1): the count of interior vertices, then one block
    # of 10 numbers per interior vertex, [v_prev, v, v_next, -1, k_bend, 0, 0, twist joint,
    # k_twist, 0], with k = E I / (l0 + l1) and G J / (l0 + l1) for the one flex radius. The
    # layout is not documented, so it is checked before it is used.
    fb = model.flex_bending
    adr = int(model.flex_bendingadr[0])
    n_int = len(s) - 2
    if int(round(fb[adr])) != n_int:
        raise RuntimeError(f"unexpected flex_bending layout: header {fb[adr]} != {n_int}")
    scaled = 0
    for j in range(n_int):
        blk = fb[adr + 1 + 10 * j : adr + 11 + 10 * j]
        v = int(round(blk[1]))
        if blk[3] != -1.0 or not math.isclose(blk[4] / blk[8], 1.0 + p.poisson_ratio, rel_tol=1e-6):
            raise RuntimeError(f"unexpected flex_bending block {j}: {blk}")
        scale = (a[v] / a_ref) ** 4
        blk[4] *= scale
        blk[8] *= scale
        scaled += 1
    lay["stiffness_entries_scaled"] = scaled
    # Vertex masses from the taper: rho_eff pi a^2 over the two half edges.
    ell = np.diff(s)
    half = np.zeros_like(s)
    half[:-1] += 0.5 * ell
    half[1:] += 0.5 * ell
    node_mass = eq["effective_density_kg_m3"] * math.pi * a**2 * half
    vbody = model.flex_vertbodyid[model.flex_vertadr[0] : model.flex_vertadr[0] + len(s)]
    for i, b in enumerate(vbody):
        if b > 0:  # pinned vertices sit on the world body
            model.body_mass[b] = node_mass[i]
    data = mujoco.MjData(model)
    mujoco.mj_setConst(model, data)  # recompute quantities derived from the masses
    lay["vertex_body"] = vbody
    m = elements_per_disk
    lay["holes"] = np.array([m * n + m // 2 for n in range(p.n_disks)])
    lay["offsets"] = np.array(p.tendon_offsets_m())
    return model, lay


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # Row-wise cross product of (n, 3) arrays; np.cross is several times slower at this size.
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


class FlexTendon:
    """Discrete tendon on the flex vertices through ``data.xfrc_applied`` (numpy, per step)."""

    def __init__(self, model: mujoco.MjModel, lay: dict[str, Any]) -> None:
        self.holes = lay["holes"]
        self.nxt = self.holes + 1
        self.offsets = lay["offsets"][:, None]
        self.body = lay["vertex_body"]
        self.hole_body = self.body[self.holes]
        self.next_body = self.body[self.nxt]
        self.vadr = int(model.flex_vertadr[0])
        self.n = len(lay["s"])
        self.base = None

    def apply(self, data: mujoco.MjData, tension: float) -> None:
        x = data.flexvert_xpos[self.vadr : self.vadr + self.n]
        h = x[self.holes]
        # Tangent at each hole (central difference) and the in-plane normal t x y (+x at rest).
        t = x[self.nxt] - x[self.holes - 1]
        nrm = _cross(t, _Y[None, :])
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        pts = h + self.offsets * nrm
        if self.base is None:  # the entry point at the clamped base face (fixed)
            self.base = x[0] + self.offsets[0] * nrm[0]
        seg = np.diff(np.vstack([self.base, pts]), axis=0)
        u = seg / np.linalg.norm(seg, axis=1, keepdims=True)  # u[k]: into hole k
        f = -tension * u
        f[:-1] += tension * u[1:]
        couple = _cross(self.offsets * nrm, f)
        d = x[self.nxt] - h
        pair = _cross(couple, d) / np.sum(d * d, axis=1, keepdims=True)
        xf = data.xfrc_applied
        xf[:, :3] = 0.0
        np.add.at(xf[:, :3], self.hole_body, f - pair)
        np.add.at(xf[:, :3], self.next_body, pair)


def _loop(model, data, tendon, tension_n, n_steps, sample_every, check_every, reach, tip_v):  # noqa: ANN001, ANN202
    # The timed loop: tendon forces (numpy) then one mj_step, each timed on its own.
    step = mujoco.mj_step
    clock = time.perf_counter
    cpu_clock = time.thread_time
    step_s = step_cpu_s = 0.0
    ncon = 0
    path: list[list[float]] = []
    status = "ok"
    c0, t0 = time.thread_time(), clock()
    for i in range(1, n_steps + 1):
        tendon.apply(data, tension_n * min(data.time / job.RAMP_S, 1.0))
        a, ac = clock(), cpu_clock()
        step(model, data)
        step_s += clock() - a
        step_cpu_s += cpu_clock() - ac
        ncon += data.ncon
        if i % check_every == 0:
            x = data.flexvert_xpos
            if not np.all(np.isfinite(x)) or np.max(np.abs(x - job.MOUNT_POS_M)) > reach:
                status = f"unstable (diverged by t = {data.time:.2f} s)"
                break
        if i % sample_every == 0:
            path.append(data.flexvert_xpos[tip_v].tolist())
    wall, cpu = clock() - t0, time.thread_time() - c0
    return wall, cpu, (step_s, step_cpu_s), ncon, i, status, path


def simulate(
    dt: float,
    elements_per_disk: int = 4,
    tension_n: float = job.DEFAULT_TENSION_N,
    sim_s: float = job.SIM_S,
):
    """One 5 s job at step ``dt``; wall/CPU time in total and inside ``mj_step``, tip, status."""
    model, lay = build(dt, elements_per_disk)
    data = mujoco.MjData(model)
    tendon = FlexTendon(model, lay)
    n_steps = round(sim_s / dt)
    sample_every = round(0.5 / dt)
    check_every = max(1, round(0.05 / dt))
    reach = 2.0 * job.job_params().length_m()
    tip_v = int(model.flex_vertadr[0]) + len(lay["s"]) - 1
    mujoco.mj_forward(model, data)
    # The Newton solver prints "Linesearch objective is not convex" on many rod steps; the
    # counts stay in data.warning, the text would flood the benchmark's output.
    handler = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda msg: None)
    try:
        wall, cpu, (step_s, step_cpu_s), ncon, i, status, path = _loop(
            model, data, tendon, tension_n, n_steps, sample_every, check_every, reach, tip_v
        )
    finally:
        mujoco.set_mju_user_warning(handler)
    warnings = {
        name: int(data.warning[int(getattr(mujoco.mjtWarning, name))].number)
        for name in dir(mujoco.mjtWarning)
        if name.startswith("mjWARN_") and data.warning[int(getattr(mujoco.mjtWarning, name))].number
    }
    if any(w in warnings for w in ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL")):
        status = "unstable (MuJoCo reset the state)"
    tip = data.flexvert_xpos[tip_v]
    return {
        "dt_s": dt,
        "steps": i,
        "wall_s": wall,
        "cpu_s": cpu,
        "mj_step_s": step_s,
        "mj_step_cpu_s": step_cpu_s,
        "tendon_s": wall - step_s,
        "status": status,
        "tip_pos_m": tip.tolist() if status == "ok" else None,
        "tip_path_m": path,
        "nv": int(model.nv),
        "mean_ncon": ncon / max(i, 1),
        "warnings": warnings,
        "max_speed_end_m_s": float(np.max(np.abs(data.qvel))) if status == "ok" else None,
        "stiffness_entries_scaled": lay["stiffness_entries_scaled"],
        "radius_ref_m": lay["a_ref"],
    }


def choose_dt(
    dt_start: float,
    elements_per_disk: int,
    tension_n: float,
    max_halvings: int,
    sim_s: float = job.SIM_S,
):
    """Halve dt until successive tips agree within ``CONVERGENCE_TOL_M``; (dt, the sweep)."""
    return job.halve_until_converged(
        lambda dt: simulate(dt, elements_per_disk, tension_n, sim_s),
        dt_start,
        max_halvings,
        CONVERGENCE_TOL_M,
    )


def carries_load(run: dict[str, Any], ours_tip: list[float], sim_s: float) -> tuple[bool, str]:
    """Whether the flex rod carried the job: stable, tip within 50 mm of ours, at rest at the end.

    The rest check needs the hold phase: it applies only when the job runs 1 s past the ramp.
    """
    if run["status"] != "ok" or run["tip_pos_m"] is None:
        return False, run["status"]
    dist = float(np.linalg.norm(np.subtract(run["tip_pos_m"], ours_tip)))
    speed = run["max_speed_end_m_s"]
    held = sim_s >= job.RAMP_S + 1.0
    rest = speed is not None and speed < 1e-2
    ok = dist < 0.05 and (rest or not held)
    state = ("at rest" if rest else "still moving") if held else "mid-ramp (short job)"
    return ok, f"stable, {state} at {sim_s:g} s, tip {1e3 * dist:.1f} mm from ours"


def run(
    quick: bool = False,
    repeats: int = 3,
    tension_n: float = job.DEFAULT_TENSION_N,
    elements_per_disk: int = 4,
    ours: job.JobResult | None = None,
    sim_s: float = job.SIM_S,
) -> dict[str, Any]:
    """The whole comparison, as a dict for the JSON record."""
    out: dict[str, Any] = {"name": "flexcomp", "tension_n": tension_n, "sim_s": sim_s}
    out["mujoco_version"] = mujoco.__version__
    if ours is None:
        ours = job.run_ours(tension_n, repeats=repeats, sim_s=sim_s)
    out["ours"] = ours.to_dict()
    if quick:
        elements_per_disk = 2
    out["elements_per_disk"] = elements_per_disk
    t0 = time.perf_counter()
    build(DT_START_S, elements_per_disk)
    out["build_s"] = time.perf_counter() - t0
    if quick:
        dt = QUICK_DT_S
        sweep = [simulate(dt, elements_per_disk, tension_n, sim_s)]
    else:
        dt, sweep = choose_dt(DT_START_S, elements_per_disk, tension_n, MAX_HALVINGS, sim_s)
    out["dt_sweep"] = [{k: v for k, v in s.items() if k != "tip_path_m"} for s in sweep]
    out["convergence_tol_m"] = CONVERGENCE_TOL_M
    if dt is None:
        out.update(status="no converged step size", carries_load=False)
        return out
    chosen = next(s for s in sweep if s["dt_s"] == dt)
    runs = [chosen] + [
        simulate(dt, elements_per_disk, tension_n, sim_s)
        for _ in range(max(0, min(repeats, 3) - 1))
    ]
    best = min(runs, key=lambda s: s["wall_s"])
    theirs = {
        "model": "MuJoCo flexcomp dim=1 rod",
        "status": chosen["status"],
        "dt_s": dt,
        "steps": chosen["steps"],
        "nv": chosen["nv"],
        "best_wall_s": best["wall_s"],
        "all_wall_s": [s["wall_s"] for s in runs],
        "best_cpu_s": min(s["cpu_s"] for s in runs),
        "best_mj_step_s": min(s["mj_step_s"] for s in runs),
        "best_mj_step_cpu_s": min(s["mj_step_cpu_s"] for s in runs),
        "tendon_s": best["tendon_s"],
        "steps_per_s": chosen["steps"] / best["wall_s"],
        "mj_step_steps_per_s": chosen["steps"] / min(s["mj_step_s"] for s in runs),
        "realtime_factor": sim_s / best["wall_s"],
        "realtime_factor_mj_step_only": sim_s / min(s["mj_step_s"] for s in runs),
        "tip_pos_m": chosen["tip_pos_m"],
        "tip_path_m": chosen["tip_path_m"],
        "mean_ncon": chosen["mean_ncon"],
        "warnings": chosen["warnings"],
        "max_speed_end_m_s": chosen["max_speed_end_m_s"],
    }
    out["theirs"] = theirs
    out["status"] = "ok" if chosen["status"] == "ok" else chosen["status"]
    ok, why = carries_load(chosen, ours.tip_pos_m, sim_s)
    out["carries_load"], out["carries_load_detail"] = ok, why
    out["speedup_wall"] = theirs["best_wall_s"] / ours.best_wall_s
    out["speedup_wall_vs_mj_step_only"] = theirs["best_mj_step_s"] / ours.best_wall_s
    out["speedup_cpu"] = theirs["best_cpu_s"] / ours.best_cpu_s if ours.best_cpu_s else None
    out["speedup_cpu_vs_mj_step_only"] = (
        theirs["best_mj_step_cpu_s"] / ours.best_cpu_s if ours.best_cpu_s else None
    )
    if theirs["tip_pos_m"] is not None:
        out["tip_distance_m"] = float(
            np.linalg.norm(np.subtract(theirs["tip_pos_m"], ours.tip_pos_m))
        )
    return out


QUICK_DT_S = 0.002
"""Step size of the quick run (2 elements per disk), s."""


def _r(x: float | None) -> str:
    return "-" if x is None else f"{x:.1f}"


def table(res: dict[str, Any]) -> str:
    """Markdown table of the comparison."""
    if res.get("status") == "skipped":
        return f"skipped: {res['reason']}"
    ours, theirs = res["ours"], res.get("theirs")
    lines = job.model_rows_table([ours, theirs])
    if theirs is not None:
        lines.append("")
        lines.append(
            f"Ours / flexcomp rod, same {res['sim_s']:g} s job: "
            f"{res['speedup_wall_vs_mj_step_only']:.1f}x faster against the flex's time inside "
            f"mj_step ({_r(res.get('speedup_cpu_vs_mj_step_only'))}x in CPU time), "
            f"{res['speedup_wall']:.1f}x with its tendon forces (Python) included "
            f"({_r(res.get('speedup_cpu'))}x CPU); flex x real time on mj_step alone "
            f"{theirs['realtime_factor_mj_step_only']:.2f}. Carries the load: "
            f"{'yes' if res['carries_load'] else 'no'} ({res['carries_load_detail']})."
        )
    sweep = res.get("dt_sweep", [])
    if sweep:
        lines += job.dt_sweep_table(sweep, "flex")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tension", type=float, default=job.DEFAULT_TENSION_N)
    parser.add_argument("--elements-per-disk", type=int, default=4)
    parser.add_argument("--sim-s", type=float, default=job.SIM_S, help="job length, s")
    args = parser.parse_args(argv)
    if args.elements_per_disk < 2 or args.elements_per_disk % 2:
        parser.error("--elements-per-disk must be even and >= 2 (disk centres on vertices)")
    res = run(args.quick, args.repeats, args.tension, args.elements_per_disk, sim_s=args.sim_s)
    print(table(res))
    if args.json:
        from secr_env._io import write_text_atomic

        write_text_atomic(args.json, json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
