"""Command line for training and evaluation (``train.py`` and ``secr-env train|evaluate``)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from secr_env.training.hyperparams import ALGOS


def _json_dict(text: str) -> dict:
    try:
        value = json.loads(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"not valid JSON: {exc}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError("must be a JSON object")
    return value


def _add_train_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--env", required=True, help="env id, e.g. SECR-Bend-v0")
    p.add_argument("--algo", choices=ALGOS, default="ppo")
    p.add_argument("--timesteps", type=int, default=None, help="default: n_timesteps of the YAML")
    p.add_argument("--n-envs", type=int, default=None, help="default: n_envs of the YAML")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env-kwargs", type=_json_dict, default={}, help="JSON object for gym.make")
    p.add_argument("--hyperparams", default=None, help="YAML merged over the shipped one")
    p.add_argument("--log-dir", default="logs", help="run dir is DIR/<env>_<algo>_s<seed>/")
    p.add_argument("--save-freq", type=int, default=0, help="checkpoint every N env steps")
    p.add_argument("--eval-freq", type=int, default=0, help="evaluate every N env steps")
    p.add_argument("--eval-episodes", type=int, default=10)
    p.add_argument("--resume", default=None, metavar="CHECKPOINT")
    p.add_argument("--device", choices=("cpu", "auto"), default="cpu")
    p.add_argument(
        "--normalize", action="store_true", default=None, help="VecNormalize (default: YAML)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--torch-threads", type=int, default=1, help="1 (default) for determinism")
    p.add_argument("-v", "--verbose", type=int, default=0)


def _cmd_train(args: argparse.Namespace) -> int:
    from secr_env.sim.warnings import install_mujoco_warning_handler
    from secr_env.training.run import (
        TrainConfig,
        exit_code,
        install_signal_handlers,
        restore_signal_handlers,
        train,
    )

    install_mujoco_warning_handler()
    cfg = TrainConfig(
        env=args.env,
        algo=args.algo,
        timesteps=args.timesteps,
        n_envs=args.n_envs,
        seed=args.seed,
        env_kwargs=args.env_kwargs,
        hyperparams=args.hyperparams,
        log_dir=args.log_dir,
        save_freq=args.save_freq,
        eval_freq=args.eval_freq,
        eval_episodes=args.eval_episodes,
        resume=args.resume,
        device=args.device,
        normalize=args.normalize,
        progress=not args.no_progress,
        torch_threads=args.torch_threads,
        verbose=args.verbose,
    )
    previous = install_signal_handlers()
    try:
        result = train(cfg)
    except KeyboardInterrupt:
        print("interrupted before training started; nothing saved", file=sys.stderr)
        return 130
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        restore_signal_handlers(previous)
    state = "interrupted" if result.interrupted else "finished"
    print(f"{state} at {result.num_timesteps} steps; saved {result.model_path}")
    return exit_code(result)


def add_train_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``train`` (``set_defaults(func=...)``, the function returns the exit code)."""
    p = subparsers.add_parser("train", help="train a PPO/SAC/TD3 policy on an environment")
    _add_train_args(p)
    p.set_defaults(func=_cmd_train)
    return p


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from secr_env.sim.warnings import install_mujoco_warning_handler
    from secr_env.training.evaluation import evaluate, format_report

    install_mujoco_warning_handler()
    try:
        r = evaluate(
            args.model,
            args.env,
            episodes=args.episodes,
            seed=args.seed,
            video=args.video,
            algo=args.algo,
            env_kwargs=args.env_kwargs,
            deterministic=not args.stochastic,
            device=args.device,
        )
    except (ValueError, FileNotFoundError, ImportError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(format_report(r))
    return 0


def add_evaluate_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``evaluate`` (``set_defaults(func=...)``, the function returns the exit code)."""
    p = subparsers.add_parser("evaluate", help="evaluate a saved policy (success rate, 95% CI)")
    p.add_argument("model", help="a .zip saved by training")
    p.add_argument("--env", default=None, help="default: from config.json next to the model")
    p.add_argument("--algo", choices=ALGOS, default=None, help="default: read from the model")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env-kwargs", type=_json_dict, default=None)
    p.add_argument("--video", default=None, help="MP4 path (needs imageio)")
    p.add_argument("--stochastic", action="store_true", help="sample actions")
    p.add_argument("--device", choices=("cpu", "auto"), default="cpu")
    p.add_argument("--json", action="store_true", help="print the full report as JSON")
    p.set_defaults(func=_cmd_evaluate)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``train.py``: the ``train`` command's arguments, without a sub-command."""
    parser = argparse.ArgumentParser(prog="train.py", description="Train a policy on secr_env.")
    _add_train_args(parser)
    return _cmd_train(parser.parse_args(argv))
