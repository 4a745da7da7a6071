"""Policies: one interface (:class:`Policy`) for scripted and trained controllers, and the one
episode loop that runs them (:func:`run_episode`).

* :mod:`secr_env.policies.scripted`: open-loop servo profiles over time (they read
  ``info["time"]``), :class:`TunedGraspPolicy`, the tuned grasp of the episode's object, and
  :class:`ClosedLoopGraspPolicy`, that grasp steered towards the object, and
  :class:`ContactWrapPolicy`, a wrap closed on contact for objects of any size;
* :mod:`secr_env.policies.trained`: trained policies exported to NumPy (:class:`MlpActor`,
  they read the observation); an SB3 model is adapted by
  :class:`secr_env.training.evaluation.SB3Policy`;
* :class:`RandomPolicy` and :class:`NoisyPolicy` (:mod:`secr_env.policies.base`).
"""

from secr_env.policies.base import NoisyPolicy, Policy, RandomPolicy
from secr_env.policies.rollout import EpisodeResult, Transition, run_episode
from secr_env.policies.scripted import (
    POLICIES,
    ClosedLoopGraspPolicy,
    ContactWrapPolicy,
    ContractBendPolicy,
    CurlPolicy,
    GraspPolicy,
    ScriptedPolicy,
    TunedGraspPolicy,
    UncurlPolicy,
)

__all__ = [
    "POLICIES",
    "ClosedLoopGraspPolicy",
    "ContactWrapPolicy",
    "ContractBendPolicy",
    "CurlPolicy",
    "EpisodeResult",
    "GraspPolicy",
    "NoisyPolicy",
    "Policy",
    "RandomPolicy",
    "ScriptedPolicy",
    "Transition",
    "TunedGraspPolicy",
    "UncurlPolicy",
    "run_episode",
]
