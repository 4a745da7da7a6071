"""Scripted open-loop policies: servo command profiles over time.

Each policy maps the environment's elapsed time (s) to the normalised action
``[bending, contraction A, contraction B]`` in [-1, 1] (-1 = servo at rest). Call
:meth:`ScriptedPolicy.act` with the environment (or its ``info["time"]``) every step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from secr_env.tasks.grasp import GRASP_DESIGNS

REST = -1.0


def _ramp(t: float, start: float, duration: float, lo: float, hi: float) -> float:
    """Linear ramp from ``lo`` to ``hi`` between ``start`` and ``start + duration`` (s)."""
    if duration <= 0:
        return hi if t >= start else lo
    u = min(max((t - start) / duration, 0.0), 1.0)
    return lo + (hi - lo) * u


@dataclass(frozen=True)
class ScriptedPolicy:
    """Base: subclasses implement :meth:`action_at`."""

    name: str = "scripted"

    def action_at(self, t: float) -> np.ndarray:
        raise NotImplementedError

    def act(self, t: float) -> np.ndarray:
        """Action (float32, shape (3,)) at elapsed time ``t`` (s)."""
        return np.asarray(self.action_at(float(t)), dtype=np.float32)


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
        return np.array([_ramp(t, 0.0, self.duration_s, REST, self.level), REST, REST])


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
        return np.array([bend, REST, REST])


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
        return np.array([b, c, c])


@dataclass(frozen=True)
class GraspPolicy(ScriptedPolicy):
    """Wrap: ramp the bending servo to the object's level over ``wrap_s`` and hold it through
    the release and the hold phase (levels: :data:`secr_env.tasks.grasp.GRASP_DESIGNS`)."""

    name: str = "grasp"
    level: float = 0.2
    wrap_s: float = 2.0

    @classmethod
    def for_object(cls, obj: str, variant: str = "secr") -> GraspPolicy:
        """The tuned policy for ``obj`` on robot ``variant`` ("secr" or "ccecr")."""
        if variant not in GRASP_DESIGNS:
            raise ValueError(f"invalid variant={variant!r}: allowed {sorted(GRASP_DESIGNS)}")
        if obj not in GRASP_DESIGNS[variant]:
            raise ValueError(f"invalid object={obj!r}: allowed {sorted(GRASP_DESIGNS[variant])}")
        return cls(level=GRASP_DESIGNS[variant][obj].bend_level)

    def action_at(self, t: float) -> np.ndarray:
        return np.array([_ramp(t, 0.0, self.wrap_s, REST, self.level), REST, REST])


POLICIES = {
    "curl": CurlPolicy,
    "uncurl": UncurlPolicy,
    "contract-bend": ContractBendPolicy,
    "grasp": GraspPolicy,
}
