"""Scripted open-loop policies: servo command profiles over time.

Each policy maps the environment's elapsed time (s) to the normalised action
``[bending, contraction A, contraction B]`` in [-1, 1] (-1 = servo at rest), float32, shape
(3,). They implement :class:`secr_env.policies.Policy`: :meth:`ScriptedPolicy.act` reads the
time from ``info["time"]`` (the environments put it there at reset and at every step), and
:meth:`ScriptedPolicy.action_at` gives the action at any time ``t`` (s).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from secr_env._checks import check_int, check_real
from secr_env.tasks.grasp import GRASP_DESIGNS, design_key

REST = -1.0


def _command(bend: float, contract_a: float, contract_b: float) -> np.ndarray:
    """The action ``[bend, contract_a, contract_b]`` as float32, shape (3,)."""
    return np.array([bend, contract_a, contract_b], dtype=np.float32)


def _ramp(t: float, start: float, duration: float, lo: float, hi: float) -> float:
    """Linear ramp from ``lo`` to ``hi`` between ``start`` and ``start + duration`` (s)."""
    if duration <= 0:
        return hi if t >= start else lo
    u = min(max((t - start) / duration, 0.0), 1.0)
    return lo + (hi - lo) * u


@dataclass(frozen=True)
class ScriptedPolicy:
    """Base of the open-loop profiles: subclasses implement :meth:`action_at`.

    A scripted policy is stateless: :meth:`reset` does nothing and the action depends on the
    time only.
    """

    name: str = "scripted"

    def action_at(self, t: float) -> np.ndarray:
        """The action at elapsed time ``t`` (s): float32, shape (3,), in [-1, 1]."""
        raise NotImplementedError

    def reset(self) -> None:
        """Nothing to reset (the profile depends on the time only)."""

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The :class:`~secr_env.policies.Policy` step: the action at ``info["time"]`` (s);
        ``obs`` is not read. For the action at a given time, call :meth:`action_at`."""
        return np.asarray(self.action_at(float(info["time"])), dtype=np.float32)


@dataclass(frozen=True)
class CurlPolicy(ScriptedPolicy):
    """Curl: ramp the bending servo from rest to ``level`` over ``duration_s``, then hold.

    With the material stiffness law the distal (smaller, relatively softer) joints close first,
    so the arm curls from the tip, as an elephant's trunk does.
    """

    name: str = "curl"
    level: float = 1.0
    duration_s: float = 2.0

    def action_at(self, t: float) -> np.ndarray:
        return _command(_ramp(t, 0.0, self.duration_s, REST, self.level), REST, REST)


@dataclass(frozen=True)
class UncurlPolicy(ScriptedPolicy):
    """Uncurl: curl fully within ``curl_s``, hold, then release slowly over ``uncurl_s``.

    As the tension falls each joint opens when its spring torque exceeds the tendon's, so the
    stiff base opens first and the tip last: the arm unrolls towards the tip, like an octopus
    reaching.
    """

    name: str = "uncurl"
    curl_s: float = 1.0
    hold_s: float = 0.5
    uncurl_s: float = 2.0

    def action_at(self, t: float) -> np.ndarray:
        if t < self.curl_s + self.hold_s:
            bend = _ramp(t, 0.0, self.curl_s, REST, 1.0)
        else:
            bend = _ramp(t, self.curl_s + self.hold_s, self.uncurl_s, 1.0, REST)
        return _command(bend, REST, REST)


@dataclass(frozen=True)
class ContractBendPolicy(ScriptedPolicy):
    """Contract then bend (paper Figs. 7 and 8(b)): both contraction servos to full over
    ``contract_s``, then the bending servo to ``bend_level`` over ``bend_s``."""

    name: str = "contract-bend"
    contract_s: float = 1.0
    bend_s: float = 2.0
    bend_level: float = 1.0

    def action_at(self, t: float) -> np.ndarray:
        c = _ramp(t, 0.0, self.contract_s, REST, 1.0)
        b = _ramp(t, self.contract_s, self.bend_s, REST, self.bend_level)
        return _command(b, c, c)


@dataclass(frozen=True)
class GraspPolicy(ScriptedPolicy):
    """Wrap: ramp the bending servo to the object's level over ``wrap_s``, hold it until the
    support is taken away at ``release_s``, then add ``squeeze`` over ``squeeze_s`` and hold
    that to the end (levels and squeezes: :data:`secr_env.tasks.grasp.GRASP_DESIGNS`).

    ``release_s`` (s) must be the environment's ``grasp_time_s`` (default 3 s) for the squeeze
    to start at the release; :meth:`for_object` and :meth:`TunedGraspPolicy.for_env` set it.
    """

    name: str = "grasp"
    level: float = 0.2
    wrap_s: float = 2.0
    squeeze: float = 0.0
    release_s: float = 3.0
    squeeze_s: float = 0.5

    def __post_init__(self) -> None:
        check_real("squeeze", self.squeeze, 0.0, 2.0, lo_open=False)
        for name in ("release_s", "squeeze_s"):
            value = getattr(self, name)
            check_real(name, value, 0.0, math.inf, lo_open=False, hi_open=True, unit="s")

    @classmethod
    def for_object(cls, obj: str, variant: str = "secr", release_s: float = 3.0) -> GraspPolicy:
        """The tuned policy for ``obj`` on robot ``variant`` (a key of ``GRASP_DESIGNS``:
        "secr", "ccecr" or "ccecr_planar"), for an environment that takes the support away at
        ``release_s`` (s, its ``grasp_time_s``)."""
        if variant not in GRASP_DESIGNS:
            raise ValueError(f"invalid variant={variant!r}: allowed {sorted(GRASP_DESIGNS)}")
        if obj not in GRASP_DESIGNS[variant]:
            raise ValueError(f"invalid object={obj!r}: allowed {sorted(GRASP_DESIGNS[variant])}")
        design = GRASP_DESIGNS[variant][obj]
        return cls(level=design.bend_level, squeeze=design.hold_squeeze, release_s=release_s)

    def action_at(self, t: float) -> np.ndarray:
        bend = _ramp(t, 0.0, self.wrap_s, REST, self.level)
        if self.squeeze > 0.0 and t >= self.release_s:
            held = min(self.level + self.squeeze, 1.0)
            bend = _ramp(t, self.release_s, self.squeeze_s, self.level, held)
        return _command(bend, REST, REST)


@dataclass(frozen=True)
class TunedGraspPolicy:
    """The tuned :class:`GraspPolicy` of whichever object the episode holds.

    Reads the object from ``info["object"]`` (the grasp environments put it there at reset and
    at every step), so one instance runs episodes with a random object. Stateless.

    Args:
        variant: a key of ``GRASP_DESIGNS``: robot family ``"secr"`` or ``"ccecr"``, or
            ``"ccecr_planar"`` (the fast CCECR model's own designs; see :meth:`for_env`).
        release_s: when the environment takes the support away (s, its ``grasp_time_s``),
            where the squeeze after release starts (:class:`GraspPolicy`).
    """

    variant: str = "secr"
    release_s: float = 3.0

    def __post_init__(self) -> None:
        if self.variant not in GRASP_DESIGNS:
            raise ValueError(f"invalid variant={self.variant!r}: allowed {sorted(GRASP_DESIGNS)}")
        inf = math.inf
        check_real("release_s", self.release_s, 0.0, inf, lo_open=False, hi_open=True, unit="s")

    @classmethod
    def for_env(cls, env: Any) -> TunedGraspPolicy:
        """The policy for the robot and release time of grasp environment ``env`` (a
        gymnasium env)."""
        u = env.unwrapped
        return cls(design_key(u.params), release_s=float(u.grasp_time_s))

    def reset(self) -> None:
        """Nothing to reset (the object is read from every step's ``info``)."""

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The tuned grasp of ``info["object"]`` at ``info["time"]`` (s); float32, shape (3,)."""
        script = GraspPolicy.for_object(str(info["object"]), self.variant, self.release_s)
        return script.action_at(float(info["time"]))


@dataclass(frozen=True)
class ClosedLoopGraspPolicy(TunedGraspPolicy):
    """The tuned grasp of ``info["object"]``, steered across the bending plane towards the
    object with the contraction servos (closed loop on the object's position).

    The bending servo follows the object's :class:`GraspPolicy` profile. The two contraction
    tendons lie across the bending tendon's plane, so pulling one of them bends the arm out of
    that plane (world y): each step the policy pulls the one on the object's side by
    ``|y| / steer_m`` of its travel (at most all of it), where ``y`` is the object's centre
    (``info["object_pos"]``, m, world frame; the arm hangs at y = 0). A held object whose
    centre of mass sits beside the thin arm tips off it; steering puts the arm under it. One
    contraction servo at full pull moves the middle of the SECR arm by about 17 mm; ``steer_m``
    = 8 mm was the best of 17, 8 and 4 mm on the SECR box 10 mm off its pose (see
    ``docs/grasp-physics.md``).

    Args:
        variant: a key of ``GRASP_DESIGNS`` (as :class:`TunedGraspPolicy`).
        steer_m: object offset (m) that commands one contraction servo's full travel (> 0).
    """

    steer_m: float = 0.008

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (isinstance(self.steer_m, (int, float)) and 0.0 < self.steer_m < 1.0):
            raise ValueError(f"invalid steer_m={self.steer_m!r}: allowed a length in (0, 1) m")

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The steered grasp action (float32, shape (3,)) for the step's ``info``: reads
        ``time`` (s), ``object`` and ``object_pos`` (m)."""
        bend = float(super().act(obs, info)[0])  # the tuned grasp's bend command
        d = min(max(float(info["object_pos"][1]) / self.steer_m, -1.0), 1.0)
        # -1 is a servo at rest: the servo on the object's side pulls by |d| of its travel.
        return _command(bend, REST + max(-d, 0.0), REST + max(d, 0.0))


class ContactWrapPolicy:
    """A wrap closed on contact, for an object of any size: no per-object tuning.

    The bending command rises from rest at ``rate_per_s`` (normalised units per second) until
    the arm wraps the object -- ``info["wrap_angle"] >= wrap_rad`` with at least
    ``min_contacts`` robot-object contacts -- then stops rising and adds ``squeeze`` (the
    same units) over the next ``squeeze_s``; the command never exceeds full pull and is held
    through the release and the hold phase. If the arm never wraps, it ends at full pull. The
    contraction servos steer across the bending plane as in :class:`ClosedLoopGraspPolicy`.

    The defaults were chosen once, on SECR cylinders of 0.33-1.67x the nominal radius (of
    three settings tried, the one that held all five); they are not tuned per object or robot.

    Two options (off by default) keep the arm from pushing the object into its support, which
    throws the object at the release: with ``push_limit_n`` the held command falls at
    ``rate_per_s`` while the robot's contact force on the object (``info["contact_force"]``)
    is above it, until the support is taken away; ``repull`` is then added over ``repull_s``,
    once the arm carries the object. The SECR's tip-first coil on the printed robot's
    ``material`` law pushes the objects up into the support this way (measurements:
    docs/grasp-physics.md).

    Stateful (the level at which the wrap closed): :meth:`reset` clears it, and
    :func:`~secr_env.policies.run_episode` calls it at every reset.

    Args:
        rate_per_s: rise of the bending command (normalised units per s, > 0).
        wrap_rad: wrap angle (rad, in (0, 2 pi]) that closes the wrap.
        min_contacts: robot-object contacts (>= 1) that close the wrap.
        squeeze: command added once the wrap closed (>= 0).
        squeeze_s: time (s, >= 0) over which the squeeze is added.
        steer_m: object offset across the plane (m, > 0) that commands one contraction servo's
            full travel.
        push_limit_n: contact force (N, > 0) above which the closed wrap backs off before the
            release; None: never.
        repull: command added after the release (>= 0), over ``repull_s`` (s, > 0).
    """

    def __init__(
        self,
        rate_per_s: float = 0.8,
        wrap_rad: float = 1.0,
        min_contacts: int = 2,
        squeeze: float = 0.0,
        squeeze_s: float = 0.5,
        steer_m: float = 0.008,
        push_limit_n: float | None = None,
        repull: float = 0.0,
        repull_s: float = 0.5,
    ) -> None:
        inf = math.inf
        check_real("rate_per_s", rate_per_s, 0.0, inf, hi_open=True, unit="1/s")
        check_real("wrap_rad", wrap_rad, 0.0, 2.0 * math.pi, unit="rad")
        check_real("squeeze", squeeze, 0.0, 2.0, lo_open=False)
        check_real("squeeze_s", squeeze_s, 0.0, inf, lo_open=False, hi_open=True, unit="s")
        check_real("steer_m", steer_m, 0.0, 1.0, hi_open=True, unit="m")
        check_int("min_contacts", min_contacts, 1)
        if push_limit_n is not None:
            check_real("push_limit_n", push_limit_n, 0.0, inf, hi_open=True, unit="N")
        check_real("repull", repull, 0.0, 2.0, lo_open=False)
        check_real("repull_s", repull_s, 0.0, inf, hi_open=True, unit="s")
        self.push_limit_n = None if push_limit_n is None else float(push_limit_n)
        self.repull = float(repull)
        self.repull_s = float(repull_s)
        self.rate_per_s = float(rate_per_s)
        self.wrap_rad = float(wrap_rad)
        self.min_contacts = int(min_contacts)
        self.squeeze = float(squeeze)
        self.squeeze_s = float(squeeze_s)
        self.steer_m = float(steer_m)
        self.reset()

    def reset(self) -> None:
        """Forget the closed wrap (call at every episode start)."""
        self.closed_at: tuple[float, float] | None = None  # (time s, bend level) of the close
        self._backoff = 0.0  # command taken off the closed wrap for push_limit_n
        self._last_t: float | None = None  # time (s) of the previous step
        self._released: tuple[float, float] | None = None  # (time s, command) at the release

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The action (float32, shape (3,)) for the step's ``info``: reads ``time`` (s),
        ``wrap_angle`` (rad), ``contacts`` and ``object_pos`` (m); with ``push_limit_n`` or
        ``repull`` also ``contact_force`` (N) and ``released``."""
        t = float(info["time"])
        if self.closed_at is None:
            bend = min(REST + self.rate_per_s * t, 1.0)
            wrapped = float(info["wrap_angle"]) >= self.wrap_rad
            if wrapped and int(info["contacts"]) >= self.min_contacts:
                self.closed_at = (t, bend)
        if self.closed_at is not None:
            t0, level = self.closed_at
            bend = min(_ramp(t, t0, self.squeeze_s, level, level + self.squeeze), 1.0)
            released = bool(info.get("released", False))  # only the grasp task has it
            if self.push_limit_n is not None and not released and self._last_t is not None:
                if float(info["contact_force"]) > self.push_limit_n:
                    self._backoff += self.rate_per_s * (t - self._last_t)
            bend = max(bend - self._backoff, -1.0)
            if self.repull > 0.0 and released:
                if self._released is None:
                    self._released = (t, bend)
                t1, b1 = self._released
                bend = min(_ramp(t, t1, self.repull_s, b1, b1 + self.repull), 1.0)
        self._last_t = t
        d = min(max(float(info["object_pos"][1]) / self.steer_m, -1.0), 1.0)
        return _command(bend, REST + max(-d, 0.0), REST + max(d, 0.0))


POLICIES = {
    "curl": CurlPolicy,
    "uncurl": UncurlPolicy,
    "contract-bend": ContractBendPolicy,
    "grasp": GraspPolicy,
}
