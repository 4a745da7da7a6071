"""What one sweep cell runs: a pure function of the cell's inputs, deterministic per seed.

Each study is a function ``inputs -> outputs`` (two flat dicts of JSON values). Inputs are the
study's settings (below) plus ``robot.<field>`` overrides of
:class:`~secr_env.model.params.RobotParams` and ``seed``; every other key is an error.

``grasp``: one episode of the grasp environment of ``variant`` with ``object`` at ``size_scale``
and ``mass_scale`` times its nominal size and mass (the grasp task's reset options: a larger
object is placed with its face towards the arm and its top where the nominal one has them),
driven by ``controller``: ``contact_wrap`` (default,
:class:`~secr_env.policies.ContactWrapPolicy`; ``policy.<arg>`` overrides its arguments),
``tuned`` (the closed-loop grasp tuned per object at its nominal size) or ``shipped`` (the PPO
policy shipped for SECR-Grasp-v0, on its observation). Outputs: ``held`` (the episode's
success), ``failure`` (``held``; ``no_wrap``: at no step a wrap angle of 1 rad with 2 robot
contacts; ``servo_stall``: the bending tendon reached 98 % of the stall tension; ``slip``:
lost although wrapped, below stall; ``diverged``), the level at which the contact wrap
closed, the final wrap angle and contacts, the peak bending-tendon tension and the stall
tension (N), the object's half extents (m) and mass (kg), the robot's mass (kg) and their
ratio, and with ``domain_randomization`` (the environment keyword, e.g. ``{stiffness: [0.8,
1.2]}``) the factors drawn for the episode (``factor_<key>``). Not classified: notch opening,
and the steel tendon's own strength (not modelled).

``curl``: the bending servo ramped from rest to ``level`` over ``duration_s`` in the Bend
environment; a joint *closes* when its rolling angle (the larger of its two axes) first
reaches ``close_frac`` of the notch angle. Outputs: the closing order (joint indices, base =
0), the first joint to close and when (s), how many closed.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable
from typing import Any

import numpy as np

from secr_env.model import names as nm
from secr_env.model.params import RobotParams
from secr_env.policies import ContactWrapPolicy

#: The study settings each study reads, with their defaults (``robot.*`` and ``policy.*``
#: keys come on top; ``seed`` is always given).
STUDY_DEFAULTS: dict[str, dict[str, Any]] = {
    "grasp": {
        "variant": "secr",
        "object": "cylinder",
        "size_scale": 1.0,
        "mass_scale": 1.0,
        "randomize": True,
        "multiccd": True,
        "domain_randomization": None,
        "controller": "contact_wrap",
    },
    "curl": {"variant": "secr", "level": 1.0, "duration_s": 3.0, "close_frac": 0.9},
}
#: The ``policy.<arg>`` inputs: ContactWrapPolicy's arguments.
_POLICY_ARGS = tuple(inspect.signature(ContactWrapPolicy).parameters)
#: Grasp controllers: the contact-closed wrap; the closed-loop grasp tuned per object at its
#: nominal size (``ClosedLoopGraspPolicy``); the PPO policy shipped for SECR-Grasp-v0.
CONTROLLERS = ("contact_wrap", "tuned", "shipped")
# "Wrapped" for the failure classes: ContactWrapPolicy's default closing condition.
_WRAPPED_RAD, _WRAPPED_CONTACTS = 1.0, 2
_STALL_FRACTION = 0.98


def _split(study: str, inputs: dict[str, Any]) -> tuple[dict, dict, dict]:
    """(settings with defaults, robot overrides, policy overrides); ValueError for a key the
    study does not read."""
    settings = dict(STUDY_DEFAULTS[study])
    robot: dict[str, Any] = {}
    policy: dict[str, Any] = {}
    fields = {f.name for f in dataclasses.fields(RobotParams)} - {"name"}
    for key, value in inputs.items():
        if key == "seed":
            continue
        if key.startswith("robot."):
            name = key[len("robot.") :]
            if name not in fields:
                raise ValueError(f"invalid input {key!r}: {name!r} is not a RobotParams field")
            robot[name] = value
        elif key.startswith("policy.") and study == "grasp":
            name = key[len("policy.") :]
            if name not in _POLICY_ARGS:
                raise ValueError(f"invalid input {key!r}: allowed policy.{list(_POLICY_ARGS)}")
            policy[name] = value
        elif key in settings:
            settings[key] = value
        else:
            allowed = sorted(settings) + ["robot.<field>"]
            if study == "grasp":
                allowed.append("policy.<arg>")
            raise ValueError(f"invalid input {key!r} for study {study!r}: allowed {allowed}")
    return settings, robot, policy


def _checked(study: str, inputs: dict[str, Any]) -> tuple[dict, dict, dict]:
    """:func:`_split`, with the grasp inputs that must fit together checked too."""
    settings, robot, policy = _split(study, inputs)
    if study == "grasp":
        controller = settings["controller"]
        if controller not in CONTROLLERS:
            raise ValueError(f"invalid controller={controller!r}: allowed {list(CONTROLLERS)}")
        if controller == "shipped" and settings["variant"] != "secr":
            raise ValueError("controller 'shipped' exists for variant 'secr' only")
        if policy and controller != "contact_wrap":
            raise ValueError("policy.<arg> inputs are for controller 'contact_wrap'")
        if "mass_scale" in inputs and "object_mass" in (settings["domain_randomization"] or {}):
            raise ValueError("give mass_scale or domain_randomization's object_mass, not both")
    return settings, robot, policy


def check_inputs(study: str, inputs: dict[str, Any]) -> None:
    """ValueError for an unknown study, an input it does not read, or inputs that do not fit
    together (a controller and its robot; a mass given twice); no simulation."""
    if study not in STUDIES:
        raise ValueError(f"invalid study={study!r}: allowed {sorted(STUDIES)}")
    _checked(study, inputs)


def grasp_cell(inputs: dict[str, Any]) -> dict[str, Any]:
    """One grasp episode (see the module docstring); ``inputs`` must hold ``seed``."""
    import gymnasium as gym

    import secr_env  # noqa: F401  (registers the ids)
    from secr_env.envs.registration import env_id
    from secr_env.policies import ClosedLoopGraspPolicy, run_episode
    from secr_env.tasks.grasp import design_key

    settings, robot, policy_kw = _checked("grasp", inputs)
    controller = settings["controller"]
    extra: dict[str, Any] = {}
    if controller == "shipped":
        from secr_env.policies.trained import load_shipped

        actor = load_shipped("SECR-Grasp-v0")
        extra = dict(actor.metadata.get("env_kwargs") or {})
    env = gym.make(
        env_id(settings["variant"], "Grasp"),
        object=settings["object"],
        randomize=bool(settings["randomize"]),
        multiccd=bool(settings["multiccd"]),
        robot=robot,
        domain_randomization=settings["domain_randomization"],
        **extra,
    )
    try:
        u: Any = env.unwrapped
        policy: Any
        if controller == "contact_wrap":
            policy = ContactWrapPolicy(**policy_kw)
        elif controller == "tuned":
            policy = ClosedLoopGraspPolicy(design_key(u.params))
        else:
            policy = actor
        peak = [0.0]
        wrapped = [False]

        def on_step(tr: Any) -> None:
            peak[0] = max(peak[0], float(u.idx.tendon_tensions(u.data)[0]))
            wrap = float(tr.next_info["wrap_angle"]) >= _WRAPPED_RAD
            wrapped[0] |= wrap and int(tr.next_info["contacts"]) >= _WRAPPED_CONTACTS

        options = {"size_scale": settings["size_scale"], "mass_scale": settings["mass_scale"]}
        if "object_mass" in (settings["domain_randomization"] or {}):
            del options["mass_scale"]  # the drawn factor sets the mass
        result = run_episode(
            env, policy, seed=int(inputs["seed"]), options=options, on_step=on_step
        )
        info = result.info
        h = u.task.objects[str(info["object"])]
        object_mass = float(u.model.body_mass[h.body])
        robot_mass = float(u.model.body_subtreemass[u.model.body(nm.disk(0)).id])
        stall = float(u.params.max_tendon_tension_n())
        held = bool(info["is_success"])
        if held:
            failure = "held"
        elif info.get("sim_unstable"):
            failure = "diverged"
        elif not wrapped[0]:
            failure = "no_wrap"
        elif peak[0] >= _STALL_FRACTION * stall:
            failure = "servo_stall"
        else:
            failure = "slip"
        half = u.task.half_extents[0]
        drawn = {f"factor_{k}": v for k, v in u.domain_factors.items()}
        return {
            **drawn,
            "held": held,
            "failure": failure,
            "wrap_closed_level": (
                float(policy.closed_at[1])
                if controller == "contact_wrap" and policy.closed_at is not None
                else None
            ),
            "wrap_angle_rad": float(info["wrap_angle"]),
            "contacts": int(info["contacts"]),
            "peak_bend_tension_n": peak[0],
            "stall_tension_n": stall,
            "object_half_x_m": float(half[0]),
            "object_half_y_m": float(half[1]),
            "object_half_z_m": float(half[2]),
            "object_mass_kg": object_mass,
            "robot_mass_kg": robot_mass,
            "mass_ratio": object_mass / robot_mass,
            "episode_steps": int(result.length),
        }
    finally:
        env.close()


def curl_cell(inputs: dict[str, Any]) -> dict[str, Any]:
    """One curl (see the module docstring); ``inputs`` must hold ``seed``."""
    import gymnasium as gym

    import secr_env  # noqa: F401
    from secr_env.envs.registration import env_id
    from secr_env.policies import CurlPolicy, run_episode

    settings, robot, _ = _checked("curl", inputs)
    env = gym.make(env_id(settings["variant"], "Bend"), robot=robot)
    try:
        u: Any = env.unwrapped
        angles = u.observation_layout.slice("rolling_angle_rad")
        rows: list[np.ndarray] = []
        policy = CurlPolicy(
            level=float(settings["level"]), duration_s=float(settings["duration_s"])
        )
        run_episode(
            env,
            policy,
            seed=int(inputs["seed"]),
            on_step=lambda tr: rows.append(np.abs(tr.next_obs[angles])),
        )
        n_axes = 2 if u.params.rolling_axes == "two" else 1
        a = np.array(rows).reshape(len(rows), -1, n_axes).max(axis=2)
        closed = a >= float(settings["close_frac"]) * u.params.notch_angle_rad
        first_step = np.where(closed.any(axis=0), closed.argmax(axis=0), -1)
        order = [
            int(j)
            for j in np.argsort(np.where(first_step < 0, 1 << 30, first_step), kind="stable")
            if first_step[j] >= 0
        ]
        dt = float(u.dt)
        return {
            "close_order": ",".join(str(j) for j in order),
            "first_closed_joint": order[0] if order else None,
            "first_close_time_s": (int(first_step[order[0]]) + 1) * dt if order else None,
            "n_closed": len(order),
            "n_joints": int(a.shape[1]),
        }
    finally:
        env.close()


#: Study name -> cell function.
STUDIES: dict[str, Callable[[dict[str, Any]], dict[str, Any]]] = {
    "grasp": grasp_cell,
    "curl": curl_cell,
}
