"""Compare a trained policy with baselines on held-out seeds.

For ``--env ID`` this runs ``--episodes`` episodes (seeds ``--seed .. --seed + N - 1``, disjoint
from the training seeds) with each policy and prints the success rate (95 % Wilson interval),
the mean return and, for Bend, the median final tip error:

* ``random``: uniform random actions (seeded once per setting);
* ``scripted``: the scripted grasp (Grasp ids only, the tuned policy of each episode's object);
* ``trained``: ``--model PATH`` (VecNormalize statistics next to it are applied, frozen).

Every policy runs in the same loop, :func:`secr_env.policies.run_episode`.

Run: ``PYTHONPATH=. python benchmarks/compare_policies.py --env SECR-Bend-v0 --model
runs/SECR-Bend-v0_ppo_s0/best_model.zip --episodes 100 --seed 1000``; for the grasp, per
object: ``--env SECR-Grasp-v0 --model shipped --objects all``. ``--model`` takes an SB3
checkpoint (.zip), a policy file (.npz) or ``shipped``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies import Policy, RandomPolicy, TunedGraspPolicy, run_episode
from secr_env.policies.rollout import make_env
from secr_env.training.evaluation import load_policy, wilson_interval


def make_policy(policy: str, env, seed: int, model: str | None, env_id: str) -> Policy:
    """The policy named ``policy`` (random, scripted or trained) for ``env``."""
    if policy == "random":
        return RandomPolicy(seed)
    if policy == "scripted":
        return TunedGraspPolicy.for_env(env)
    if policy == "trained":
        if model is None:
            raise ValueError("policy 'trained' needs --model")
        return load_policy(model, env_id)
    raise ValueError(f"invalid policy={policy!r}: allowed ['random', 'scripted', 'trained']")


def run(
    env_id: str,
    policy: str,
    episodes: int,
    seed: int,
    model: str | None,
    env_kwargs: dict | None = None,
) -> dict:
    env = make_env(env_id, **(env_kwargs or {}))
    actor = make_policy(policy, env, seed, model, env_id)
    successes, returns, tip_errors = [], [], []
    for i in range(episodes):
        r = run_episode(env, actor, seed=seed + i)
        successes.append(r.success)
        returns.append(r.episode_return)
        if "tip_error" in r.info:
            tip_errors.append(r.info["tip_error"])
    env.close()
    k = sum(successes)
    lo, hi = wilson_interval(k, episodes)
    out = {
        "env": env_id,
        "env_kwargs": env_kwargs or {},
        "policy": policy,
        "episodes": episodes,
        "success_rate": k / episodes,
        "success_ci95": [lo, hi],
        "mean_return": float(np.mean(returns)),
    }
    if tip_errors:
        out["median_tip_error_m"] = float(np.median(tip_errors))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", required=True)
    parser.add_argument("--model")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument(
        "--objects",
        default="random",
        help="Grasp ids: comma-separated objects to evaluate one by one, 'all' for the four "
        "objects, or 'random' (default: the env's random object per episode)",
    )
    parser.add_argument(
        "--env-kwargs",
        type=json.loads,
        default={},
        help='JSON merged into every setting, e.g. \'{"observation": "object"}\'',
    )
    parser.add_argument(
        "--policies",
        default=None,
        help="comma-separated subset of random,scripted,trained (default: all that apply)",
    )
    parser.add_argument("--json")
    args = parser.parse_args()
    policies = ["random"] + (["scripted"] if "Grasp" in args.env else [])
    policies += ["trained"] if args.model else []
    if args.policies:
        wanted = args.policies.split(",")
        unknown = sorted(set(wanted) - set(policies))
        if unknown:
            parser.error(f"--policies: {unknown} not available here (allowed {policies})")
        policies = [p for p in policies if p in wanted]
    if "Grasp" in args.env and args.objects != "random":
        from secr_env.tasks.grasp import OBJECTS

        objs = list(OBJECTS) if args.objects == "all" else args.objects.split(",")
        settings = [{**args.env_kwargs, "object": o} for o in objs]
    else:
        settings = [dict(args.env_kwargs)]
    rows = [
        run(args.env, p, args.episodes, args.seed, args.model, kw)
        for kw in settings
        for p in policies
    ]
    print("| setting | policy | success | 95 % CI | mean return | median tip error (mm) |")
    print("|---|---|---:|---|---:|---:|")
    for r in rows:
        tip = f"{1e3 * r['median_tip_error_m']:.1f}" if "median_tip_error_m" in r else "-"
        setting = r["env_kwargs"].get("object", "default")
        print(
            f"| {setting} | {r['policy']} | {r['success_rate']:.2f} | "
            f"[{r['success_ci95'][0]:.2f}, {r['success_ci95'][1]:.2f}] | "
            f"{r['mean_return']:.1f} | {tip} |",
            flush=True,
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
