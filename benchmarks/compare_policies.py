"""Compare a trained policy with baselines on held-out seeds.

For ``--env ID`` this runs ``--episodes`` episodes (seeds ``--seed .. --seed + N - 1``, disjoint
from the training seeds) with each policy and prints the success rate (95 % Wilson interval),
the mean return and, for Bend, the median final tip error:

* ``random``: uniform random actions (seeded);
* ``scripted``: the scripted grasp (Grasp ids only, one tuned policy per object);
* ``trained``: ``--model PATH`` (VecNormalize statistics next to it are applied, frozen).

Run: ``PYTHONPATH=. python benchmarks/compare_policies.py --env SECR-Bend-v0 --model
runs/SECR-Bend-v0_ppo_s0/best_model.zip --episodes 100 --seed 1000``.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies import GraspPolicy
from secr_env.training.evaluation import wilson_interval


def _trained_actor(model_path: str, env_id: str):
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from secr_env.training.checkpoints import load_model, vecnormalize_path_for

    model = load_model(model_path)
    vn = vecnormalize_path_for(model_path)
    norm = None
    if vn is not None:
        # Only the observation statistics are needed; a throw-away env satisfies the loader.
        dummy = DummyVecEnv([lambda: gym.make(env_id)])
        norm = VecNormalize.load(str(vn), dummy)
        norm.training = False

    def act(obs: np.ndarray, env: gym.Env) -> np.ndarray:
        o = norm.normalize_obs(obs[None]) if norm is not None else obs[None]
        return model.predict(o, deterministic=True)[0][0]

    return act


def run(env_id: str, policy: str, episodes: int, seed: int, model: str | None) -> dict:
    env = gym.make(env_id)
    rng = np.random.default_rng(seed)
    actor = _trained_actor(model, env_id) if policy == "trained" else None
    successes, returns, tip_errors = [], [], []
    for i in range(episodes):
        obs, info = env.reset(seed=seed + i)
        if policy == "scripted":
            variant = "ccecr" if env.unwrapped.params.k == 1.0 else "secr"
            script = GraspPolicy.for_object(info["object"], variant)
        done, ret = False, 0.0
        while not done:
            if policy == "random":
                a = rng.uniform(-1, 1, 3).astype(np.float32)
            elif policy == "scripted":
                a = script.act(env.unwrapped.data.time)
            else:
                a = actor(obs, env)
            obs, r, term, trunc, info = env.step(a)
            ret += r
            done = term or trunc
        successes.append(bool(info["is_success"]))
        returns.append(ret)
        if "tip_error" in info:
            tip_errors.append(info["tip_error"])
    k = sum(successes)
    lo, hi = wilson_interval(k, episodes)
    out = {
        "env": env_id,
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
    parser.add_argument("--json")
    args = parser.parse_args()
    policies = ["random"] + (["scripted"] if "Grasp" in args.env else [])
    policies += ["trained"] if args.model else []
    rows = [run(args.env, p, args.episodes, args.seed, args.model) for p in policies]
    print("| policy | success | 95 % CI | mean return | median tip error (mm) |")
    print("|---|---:|---|---:|---:|")
    for r in rows:
        tip = f"{1e3 * r['median_tip_error_m']:.1f}" if "median_tip_error_m" in r else "-"
        print(
            f"| {r['policy']} | {r['success_rate']:.2f} | [{r['success_ci95'][0]:.2f}, "
            f"{r['success_ci95'][1]:.2f}] | {r['mean_return']:.1f} | {tip} |"
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
