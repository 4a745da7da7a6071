"""Policies: scripted open-loop controllers (and, later, trained ones)."""

from secr_env.policies.scripted import (
    POLICIES,
    ContractBendPolicy,
    CurlPolicy,
    GraspPolicy,
    ScriptedPolicy,
    UncurlPolicy,
)

__all__ = [
    "POLICIES",
    "ContractBendPolicy",
    "CurlPolicy",
    "GraspPolicy",
    "ScriptedPolicy",
    "UncurlPolicy",
]
