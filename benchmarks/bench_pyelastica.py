"""Our model against a PyElastica Cosserat rod of the same tapered SECR backbone.

The job (``tendon_job.py``): the SECR backbone hangs tip down from a clamped base under gravity
and its bending tendon is pulled with a tension ramped 0 -> 0.3 N over 2.5 s and held to 5 s.
Both models run the same simulated time under the same load; each at a step size that is
stable for it (ours: its own 2 ms; the rod: chosen by halving, below).

The Cosserat rod (PyElastica ``CosseratRod.straight_rod``, ``PositionVerlet``):

* **Geometry**: 248.6 mm, from the mount (0, 0, 0.46) m down along -z, clamped at the base face
  (``OneEndFixedBC``: first node and first element's directors). Outer radius a(s) from 22 mm at
  the base to 5.5 mm at the tip: the disks' geometric taper k = 0.87 per disk of length
  2 r_n is a cone, ``a(s) = a_0 (1 - s (1 - k) / (2 r_0))``.
* **Discretisation**: ``elements_per_disk`` (default 4) elements over each disk's span, so the
  element length follows the taper (3.1 mm at the tip, 10.8 mm at the base) and every disk centre
  is a node (40 elements, 41 nodes).
* **Material**: linear density of our disks (TPU 1220 kg/m^3 x solid fraction 0.7 over the tube
  wall, lumen removed) written as an effective density of the solid section (755 kg/m^3). Axial
  and shear stiffness: the TPU wall (E = 26 MPa x wall fraction). Bending and torsion: the
  notched tube's equivalent stiffness ``EI = K d`` of our joints (K the joint's rotational
  stiffness, d its centre distance). For the SECR's ``material`` law this is a constant effective
  bending modulus of the solid section, 22.1 kPa (the notches remove all but two thin bridges;
  a solid 26 MPa tube would be 2000x stiffer and barely bend under the same tension).
* **Tendon**: the same routing as our MuJoCo spatial tendon, point to point through a hole at
  every disk centre (offset e_n = 17.6 mm k^n along the first director, towards +x), entering
  parallel to the axis at the clamped base face and anchored at the tip disk's centre. Each
  step, hole k receives ``T (u_out - u_in)`` (u = unit vectors of the straight tendon segments;
  the anchor receives ``-T u_in``), applied at the disk-centre node, plus the couple
  ``(e_n d_1) x F`` on the element that starts there. This is the standard discrete tendon of
  the tendon-driven Cosserat literature (the forces a taut string exerts where it changes
  direction) and it reproduces both the tendon's bending moment ``T e`` and the backbone's axial
  compression. The kernel is compiled with numba, like PyElastica's own.
* **Damping**: ``AnalyticalLinearDamper`` with ``uniform_damping_constant`` 10 1/s (velocity
  damping, unconditionally stable), so the rod comes to rest during the hold as ours does.
* **Step size**: halve dt from ``dt_start`` until two successive step sizes give tip positions
  within 1 mm (``CONVERGENCE_TOL_M``); the larger of that pair is used, and the sweep is reported.
  A run that goes non-finite is stopped early and counted as unstable.

Timing: numba compiles PyElastica's kernels on the first steps; that warm-up (and the model
build) is timed separately and excluded. Each timed run is a fresh rod from rest.

Run: ``PYTHONPATH=. python benchmarks/bench_pyelastica.py [--quick] [--json FILE]``; needs
``pip install -e ".[bench]"`` (``pyelastica``). Without it, ``run()`` returns a skipped result.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import tendon_job as job  # noqa: E402

CONVERGENCE_TOL_M = 1e-3
"""Tip positions of two successive step sizes must agree to this, m."""
DAMPING_PER_S = 10.0
"""PyElastica uniform (velocity) damping constant, 1/s."""
DT_START_S = 8.0e-5
"""First step size of the halving sweep, s. 8e-5 s halves to 2e-5 s, just under the explicit
integrator's stability limit for this rod (2.5e-5 s diverged within 0.05 s), so the sweep can
pick the largest stable step a user would pick."""
MAX_HALVINGS = 5


def available() -> tuple[bool, str]:
    """Whether PyElastica imports, and its version or the import error."""
    try:
        import elastica  # noqa: F401
        from elastica.version import VERSION
    except Exception as exc:  # noqa: BLE001 - any import failure means "skip"
        return False, f"pyelastica not importable ({type(exc).__name__}: {exc})"
    return True, str(VERSION)


def _tendon_kernel():  # noqa: ANN202 - returns a numba function
    from numba import njit

    @njit(cache=True)
    def apply(position, directors, holes, offsets, tension, forces, torques):  # noqa: ANN001
        # Base entry point: the tendon enters the clamped base face parallel to the axis, at the
        # first hole's offset along the first director.
        prev = position[:, 0] + offsets[0] * directors[0, :, 0]
        nh = holes.shape[0]
        pts = np.empty((3, nh))
        for k in range(nh):
            pts[:, k] = position[:, holes[k]] + offsets[k] * directors[0, :, holes[k]]
        for k in range(nh):
            p = pts[:, k]
            u_in = p - prev
            u_in /= np.sqrt(u_in[0] ** 2 + u_in[1] ** 2 + u_in[2] ** 2)
            if k < nh - 1:
                u_out = pts[:, k + 1] - p
                u_out /= np.sqrt(u_out[0] ** 2 + u_out[1] ** 2 + u_out[2] ** 2)
                f = tension * (u_out - u_in)
            else:
                f = -tension * u_in
            i = holes[k]
            forces[:, i] += f
            lever = offsets[k] * directors[0, :, i]
            tau = np.empty(3)
            tau[0] = lever[1] * f[2] - lever[2] * f[1]
            tau[1] = lever[2] * f[0] - lever[0] * f[2]
            tau[2] = lever[0] * f[1] - lever[1] * f[0]
            # PyElastica's external torques are in the element's material frame.
            for r in range(3):
                torques[r, i] += (
                    directors[r, 0, i] * tau[0]
                    + directors[r, 1, i] * tau[1]
                    + directors[r, 2, i] * tau[2]
                )
            prev = p

    return apply


def build(dt: float, elements_per_disk: int = 4, tension_n: float = job.DEFAULT_TENSION_N):
    """Build the PyElastica simulation; returns ``(simulator, rod, stepper)``."""
    import elastica as ea

    p = job.job_params()
    eq = job.equivalent_rod(p)
    r = np.array(p.rolling_radii_m())
    edges = np.concatenate([[0.0], np.cumsum(2.0 * r)])
    m = elements_per_disk
    s_nodes = np.concatenate(
        [np.linspace(edges[n], edges[n + 1], m + 1)[:-1] for n in range(p.n_disks)] + [edges[-1:]]
    )
    n_el = len(s_nodes) - 1
    direction = np.array([0.0, 0.0, -1.0])
    normal = np.array([1.0, 0.0, 0.0])  # first director = tendon side (+x), as in our model
    position = job.MOUNT_POS_M[:, None] + direction[:, None] * s_nodes[None, :]
    s_mid = 0.5 * (s_nodes[1:] + s_nodes[:-1])
    radius = p.outer_radius_m * job.taper(p, s_mid)
    e_ax = eq["axial_modulus_pa"]

    class Sim(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
        pass

    sim = Sim()
    rod = ea.CosseratRod.straight_rod(
        n_el,
        job.MOUNT_POS_M.copy(),
        direction,
        normal,
        p.length_m(),
        radius,
        eq["effective_density_kg_m3"],
        youngs_modulus=e_ax,
        shear_modulus=e_ax / (2.0 * (1.0 + p.poisson_ratio)),
        position=position,
    )
    # Bending and torsion of the notched tube: scale EI and GJ from the wall modulus down to the
    # equivalent bending modulus (both scale alike, so the ratio EI / GJ keeps nu).
    rod.bend_matrix *= eq["bend_modulus_pa"] / e_ax
    sim.append(rod)
    sim.constrain(rod).using(
        ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,)
    )
    sim.add_forcing_to(rod).using(
        ea.GravityForces, acc_gravity=np.array([0.0, 0.0, -job.GRAVITY_M_S2])
    )
    holes = np.array([m * n + m // 2 for n in range(p.n_disks)], dtype=np.int64)
    offsets = np.array(p.tendon_offsets_m())
    kernel = _tendon_kernel()

    class Tendon(ea.NoForces):
        """Bending tendon through the disk-centre holes, tension ramped by ``job.tension_at``."""

        def apply_forces(self, system, time: float = 0.0) -> None:  # noqa: ANN001
            t = tension_n * min(float(time) / job.RAMP_S, 1.0)
            kernel(
                system.position_collection,
                system.director_collection,
                holes,
                offsets,
                t,
                system.external_forces,
                system.external_torques,
            )

    sim.add_forcing_to(rod).using(Tendon)
    sim.dampen(rod).using(
        ea.AnalyticalLinearDamper, uniform_damping_constant=DAMPING_PER_S, time_step=dt
    )
    sim.finalize()
    return sim, rod, ea.PositionVerlet()


def simulate(
    dt: float,
    elements_per_disk: int = 4,
    tension_n: float = job.DEFAULT_TENSION_N,
    sim_s: float = job.SIM_S,
):
    """One 5 s job at step ``dt`` (s). Returns a dict: wall/cpu seconds, tip, tip path, status."""
    t_build = time.perf_counter()
    sim, rod, stepper = build(dt, elements_per_disk, tension_n)
    build_s = time.perf_counter() - t_build
    n_steps = round(sim_s / dt)
    sample_every = round(0.5 / dt)
    path: list[list[float]] = []
    t = np.float64(0.0)
    status = "ok"
    step = stepper.step
    c0, t0 = time.thread_time(), time.perf_counter()
    check_every = max(1, round(0.05 / dt))
    reach = 2.0 * job.job_params().length_m()
    for i in range(1, n_steps + 1):
        t = step(sim, t, dt)
        if i % check_every == 0:
            # Stop a diverging run early: non-finite, or a node flung beyond twice the length.
            x = rod.position_collection
            if not np.all(np.isfinite(x)) or np.max(np.abs(x - job.MOUNT_POS_M[:, None])) > reach:
                status = f"unstable (diverged by t = {float(t):.2f} s)"
                break
        if i % sample_every == 0:
            path.append(rod.position_collection[:, -1].tolist())
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    tip = rod.position_collection[:, -1]
    vel = rod.velocity_collection
    return {
        "dt_s": dt,
        "steps": i,
        "build_s": build_s,
        "wall_s": wall,
        "cpu_s": cpu,
        "status": status,
        "tip_pos_m": tip.tolist() if status == "ok" else None,
        "tip_path_m": path,
        "max_node_speed_m_s": float(np.max(np.linalg.norm(vel, axis=0)))
        if np.all(np.isfinite(vel))
        else None,
        "n_elements": int(rod.n_elems),
    }


def warm_up(elements_per_disk: int) -> tuple[float, float]:
    """Compile numba kernels (PyElastica's and the tendon's): build + a few steps.

    Returns (wall s, CPU s of this thread). numba caches compiled kernels on disk
    (``cache=True``), so the first run on a machine pays the full compile and later runs mostly
    load the cache.
    """
    c0, t0 = time.thread_time(), time.perf_counter()
    dt = 1e-5
    sim, _, stepper = build(dt, elements_per_disk)
    t = np.float64(0.0)
    for _ in range(20):
        t = stepper.step(sim, t, dt)
    return time.perf_counter() - t0, time.thread_time() - c0


def choose_dt(
    dt_start: float,
    elements_per_disk: int,
    tension_n: float,
    max_halvings: int,
    sim_s: float = job.SIM_S,
) -> tuple[float | None, list[dict[str, Any]]]:
    """Halve dt until successive tips agree within ``CONVERGENCE_TOL_M``; (dt, the sweep)."""
    return job.halve_until_converged(
        lambda dt: simulate(dt, elements_per_disk, tension_n, sim_s),
        dt_start,
        max_halvings,
        CONVERGENCE_TOL_M,
    )


def run(
    quick: bool = False,
    repeats: int = 3,
    tension_n: float = job.DEFAULT_TENSION_N,
    elements_per_disk: int = 4,
    dt_start: float = DT_START_S,
    ours: job.JobResult | None = None,
    sim_s: float = job.SIM_S,
) -> dict[str, Any]:
    """The whole comparison; a dict for the JSON record (``status`` ``skipped`` without it).

    ``quick``: no dt sweep; one run at ``QUICK_DT_S`` (the step size the full sweep chose on the
    development machine) with 2 elements per disk, to exercise the code in a few seconds.
    """
    ok, version = available()
    out: dict[str, Any] = {"name": "pyelastica", "tension_n": tension_n, "sim_s": sim_s}
    if not ok:
        out.update(status="skipped", reason=version)
        return out
    out["pyelastica_version"] = version
    import numba

    out["numba_version"] = numba.__version__
    if ours is None:
        ours = job.run_ours(tension_n, repeats=repeats, sim_s=sim_s)
    out["ours"] = ours.to_dict()
    if quick:
        elements_per_disk = 2
    out["elements_per_disk"] = elements_per_disk
    out["rod"] = job.equivalent_rod(job.job_params())
    out["jit_warmup_s"], out["jit_warmup_cpu_s"] = warm_up(elements_per_disk)
    print(
        f"    numba warm-up (compile + build): {out['jit_warmup_s']:.1f} s "
        f"({out['jit_warmup_cpu_s']:.1f} s CPU)",
        flush=True,
    )
    if quick:
        dt = QUICK_DT_S
        sweep = [simulate(dt, elements_per_disk, tension_n, sim_s)]
    else:
        dt, sweep = choose_dt(dt_start, elements_per_disk, tension_n, MAX_HALVINGS, sim_s)
    out["dt_sweep"] = [{k: v for k, v in s.items() if k != "tip_path_m"} for s in sweep]
    out["convergence_tol_m"] = CONVERGENCE_TOL_M
    if dt is None and not quick:
        out.update(status="no converged step size", dt_s=None)
        return out
    chosen = next(s for s in sweep if s["dt_s"] == dt)
    runs = [chosen]
    for _ in range(0 if quick else max(0, min(repeats, 2) - 1)):
        runs.append(simulate(dt, elements_per_disk, tension_n, sim_s))  # more repeats: best of N
    best = min(runs, key=lambda s: s["wall_s"])
    theirs = {
        "model": "PyElastica Cosserat rod",
        "status": chosen["status"],
        "dt_s": dt,
        "steps": chosen["steps"],
        "n_elements": chosen["n_elements"],
        "best_wall_s": best["wall_s"],
        "all_wall_s": [s["wall_s"] for s in runs],
        "best_cpu_s": min(s["cpu_s"] for s in runs),
        "steps_per_s": chosen["steps"] / best["wall_s"],
        "realtime_factor": sim_s / best["wall_s"],
        "tip_pos_m": chosen["tip_pos_m"],
        "tip_path_m": chosen["tip_path_m"],
        "max_node_speed_end_m_s": chosen["max_node_speed_m_s"],
    }
    out["theirs"] = theirs
    # The fast model on the same job, timed in the same run: its ratio to PyElastica too.
    fast = job.run_ours(tension_n, repeats=repeats, sim_s=sim_s, variant="secr_planar")
    out["ours_fast"] = fast.to_dict()
    out["speedup_fast_wall"] = theirs["best_wall_s"] / fast.best_wall_s
    out["speedup_fast_cpu"] = theirs["best_cpu_s"] / fast.best_cpu_s if fast.best_cpu_s else None
    out["status"] = "ok" if theirs["status"] == "ok" else theirs["status"]
    out["speedup_wall"] = theirs["best_wall_s"] / ours.best_wall_s
    out["speedup_cpu"] = theirs["best_cpu_s"] / ours.best_cpu_s if ours.best_cpu_s else None
    if theirs["tip_pos_m"] is not None:
        out["tip_distance_m"] = float(
            np.linalg.norm(np.subtract(theirs["tip_pos_m"], ours.tip_pos_m))
        )
        out["tip_path_rms_m"] = _path_rms(ours.tip_path_m, theirs["tip_path_m"])
    return out


QUICK_DT_S = 2.0e-5
"""Step size of the quick run (2 elements per disk), s: stable for the coarser rod."""


def _path_rms(a: list[list[float]], b: list[list[float]]) -> float | None:
    n = min(len(a), len(b))
    if n == 0:
        return None
    d = np.asarray(a[:n]) - np.asarray(b[:n])
    return float(math.sqrt(np.mean(np.sum(d * d, axis=1))))


def table(res: dict[str, Any]) -> str:
    """Markdown table of the comparison."""
    if res.get("status") == "skipped":
        return f"skipped: {res['reason']}"
    ours, theirs = res["ours"], res.get("theirs")
    lines = job.model_rows_table([ours, theirs])
    if theirs is not None:
        lines.append("")
        lines.append(
            f"Ours / PyElastica, same {res['sim_s']:g} s job: {res['speedup_wall']:.0f}x faster "
            "(wall), "
            f"{res['speedup_cpu']:.0f}x (CPU time); tip distance "
            f"{1e3 * res.get('tip_distance_m', float('nan')):.1f} mm, tip path RMS "
            f"{1e3 * (res.get('tip_path_rms_m') or float('nan')):.1f} mm; numba warm-up "
            f"{res['jit_warmup_s']:.1f} s ({res.get('jit_warmup_cpu_s', float('nan')):.1f} s CPU), "
            "excluded."
        )
    if theirs is not None and res.get("speedup_fast_wall") is not None:
        cpu = res.get("speedup_fast_cpu")
        lines.append(
            f"Fast model (`secr_planar`) / PyElastica: {res['speedup_fast_wall']:.0f}x (wall)"
            + ("" if cpu is None else f", {cpu:.0f}x (CPU time)")
            + "."
        )
    sweep = res.get("dt_sweep", [])
    if sweep:
        lines += job.dt_sweep_table(sweep, "PyElastica")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tension", type=float, default=job.DEFAULT_TENSION_N)
    parser.add_argument("--elements-per-disk", type=int, default=4)
    parser.add_argument("--dt-start", type=float, default=DT_START_S)
    parser.add_argument("--sim-s", type=float, default=job.SIM_S, help="job length, s")
    args = parser.parse_args(argv)
    if args.elements_per_disk < 2 or args.elements_per_disk % 2:
        parser.error("--elements-per-disk must be even and >= 2 (disk centres on nodes)")
    res = run(
        args.quick,
        args.repeats,
        args.tension,
        args.elements_per_disk,
        args.dt_start,
        sim_s=args.sim_s,
    )
    print(table(res))
    if args.json:
        from secr_env._io import write_text_atomic

        write_text_atomic(args.json, json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
