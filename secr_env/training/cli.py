"""Command line for training and evaluation (``train.py`` and ``secr-env
train|evaluate|export``), with the error convention of :mod:`secr_env.cli`: a user error is one
line ``secr-env: error: MESSAGE`` on stderr and exit status 2."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from secr_env._io import check_output_path
from secr_env.cli import PROG, ArgumentParser, SubParsers, run_command
from secr_env.training.checkpoints import TRUST_NOTE
from secr_env.training.envs import VEC_BACKENDS
from secr_env.training.hyperparams import ALGOS


def _json_dict(text: str) -> dict:
    try:
        value = json.loads(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"not valid JSON: {exc}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError("must be a JSON object")
    return value


class _KeyValues(argparse.Action):
    """rl-zoo3's ``key:value ...`` pairs (values are Python literals, parsed, never evaluated);
    for ``--env-kwargs`` also one JSON object."""

    def __call__(self, parser, namespace, values, option_string=None):
        from secr_env._literal import parse_key_values

        items = list(values)
        if len(items) == 1 and items[0].lstrip().startswith("{"):
            if self.dest != "env_kwargs":
                parser.error(f"{option_string}: give key:value pairs (e.g. gamma:0.98)")
            try:
                value = _json_dict(items[0])
            except argparse.ArgumentTypeError as exc:  # an Action's errors are not converted
                parser.error(f"argument {option_string}: {exc}")
        else:
            if self.dest == "hyperparams" and any(v.endswith((".yml", ".yaml")) for v in items):
                parser.error(
                    f"{option_string} takes key:value pairs (as in rl-zoo3); "
                    "give a YAML file with --conf-file"
                )
            try:
                value = parse_key_values(items, option_string)
            except ValueError as exc:
                parser.error(str(exc))
        setattr(namespace, self.dest, value)


def _add_vecnormalize_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--vecnormalize",
        default=None,
        metavar="STATS",
        help="normalisation statistics (.npz; a pickled .pkl only if you trust it); default: "
        "the .npz saved next to the model",
    )


def _add_train_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--env", required=True, help="env id, e.g. SECR-Bend-v0")
    p.add_argument("--algo", choices=ALGOS, default="ppo")
    p.add_argument(
        "-n",
        "--n-timesteps",
        "--timesteps",
        dest="timesteps",
        type=int,
        default=None,
        help="default: n_timesteps of the hyper-parameters",
    )
    p.add_argument("--n-envs", type=int, default=None, help="default: n_envs of the YAML")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--env-kwargs",
        nargs="+",
        action=_KeyValues,
        default={},
        metavar="KEY:VALUE",
        help="keyword arguments of gym.make: key:value pairs (rl-zoo3) or one JSON object",
    )
    p.add_argument(
        "-conf",
        "--conf-file",
        default=None,
        metavar="YAML",
        help="an rl-zoo3 hyper-parameter file replacing the shipped one "
        "(secr_env/hyperparams/<algo>.yml)",
    )
    p.add_argument(
        "-params",
        "--hyperparams",
        nargs="+",
        action=_KeyValues,
        default={},
        metavar="KEY:VALUE",
        help="replace single hyper-parameters, e.g. n_steps:256 "
        'policy_kwargs:"dict(net_arch=[64, 64])" (Python literals, as in rl-zoo3)',
    )
    p.add_argument(
        "-f",
        "--log-folder",
        "--log-dir",
        dest="log_dir",
        default="logs",
        help="run dir is DIR/<env>_<algo>_s<seed>/",
    )
    p.add_argument("--save-freq", type=int, default=0, help="checkpoint every N env steps")
    p.add_argument("--eval-freq", type=int, default=0, help="evaluate every N env steps")
    p.add_argument("--eval-episodes", type=int, default=10)
    p.add_argument(
        "-i",
        "--trained-agent",
        "--resume",
        dest="resume",
        default=None,
        metavar="CHECKPOINT",
        help="continue from this .zip (pickled objects inside: load only checkpoints you trust)",
    )
    p.add_argument(
        "--vecnormalize",
        default=None,
        metavar="STATS",
        help="with --resume: normalisation statistics to continue (.npz; a pickled .pkl only "
        "if you trust it); default: the .npz saved next to the checkpoint",
    )
    p.add_argument("--device", choices=("cpu", "auto"), default="cpu")
    p.add_argument(
        "--normalize", action="store_true", default=None, help="VecNormalize (default: YAML)"
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="start again in a run directory that already holds a run (removes its models, "
        "statistics and evaluations); without it such a directory needs --resume",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--num-threads",
        "--torch-threads",
        dest="torch_threads",
        type=int,
        default=1,
        help="torch threads: 1 (default) for determinism",
    )
    p.add_argument(
        "--vec-backend",
        choices=VEC_BACKENDS,
        default="none",
        help="none: one process per env (default); cpu/warp: one batched vector env "
        "(secr_env.vector; warp needs secr-env[warp])",
    )
    p.add_argument(
        "--pretrain-scripted",
        type=int,
        default=0,
        metavar="EPISODES",
        help="Grasp ids: warm-start from this many scripted grasp episodes (behaviour cloning)",
    )
    p.add_argument(
        "--tensorboard",
        action="store_true",
        help="TensorBoard logs in <run dir>/tensorboard (needs the 'train' extra)",
    )
    p.add_argument("-v", "--verbose", type=int, default=0)


def _cmd_train(args: argparse.Namespace) -> int:
    from secr_env.training.run import (
        TrainConfig,
        exit_code,
        install_signal_handlers,
        restore_signal_handlers,
        train,
    )

    cfg = TrainConfig(
        env=args.env,
        algo=args.algo,
        timesteps=args.timesteps,
        n_envs=args.n_envs,
        seed=args.seed,
        env_kwargs=args.env_kwargs,
        conf_file=args.conf_file,
        hyperparams=args.hyperparams,
        log_dir=args.log_dir,
        save_freq=args.save_freq,
        eval_freq=args.eval_freq,
        eval_episodes=args.eval_episodes,
        resume=args.resume,
        vecnormalize=args.vecnormalize,
        device=args.device,
        normalize=args.normalize,
        progress=not args.no_progress,
        torch_threads=args.torch_threads,
        verbose=args.verbose,
        pretrain_episodes=args.pretrain_scripted,
        tensorboard=args.tensorboard,
        vec_backend=args.vec_backend,
        overwrite=args.overwrite,
    )
    previous = install_signal_handlers()
    try:
        result = train(cfg)
    except KeyboardInterrupt:
        print("interrupted before training started; nothing saved", file=sys.stderr)
        return exit_code(None)
    finally:
        restore_signal_handlers(previous)
    state = "interrupted" if result.interrupted else "finished"
    print(f"{state} at {result.num_timesteps} steps; saved {result.model_path}")
    return exit_code(result)


def add_train_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    """Register ``train`` (``set_defaults(func=...)``, the function returns the exit code)."""
    p = subparsers.add_parser("train", help="train a PPO/SAC/TD3 policy on an environment")
    _add_train_args(p)
    p.set_defaults(func=_cmd_train)
    return p


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from secr_env.training.evaluation import evaluate, format_report

    model = args.model_flag or args.model
    if not model or (args.model_flag and args.model and args.model_flag != args.model):
        raise ValueError("give the model once, as MODEL or --model MODEL")
    r = evaluate(
        model,
        args.env,
        episodes=args.episodes,
        seed=args.seed,
        video=args.video,
        algo=args.algo,
        env_kwargs=args.env_kwargs,
        deterministic=not args.stochastic,
        device=args.device,
        vecnormalize=args.vecnormalize,
        reset_options=args.reset_options,
    )
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(format_report(r))
    return 0


def add_evaluate_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    """Register ``evaluate`` (``set_defaults(func=...)``, the function returns the exit code)."""
    p = subparsers.add_parser(
        "evaluate",
        help="evaluate a saved policy (success rate, 95%% CI)",
        description=f"Evaluate a saved policy. {TRUST_NOTE}.",
    )
    what = (
        "a .zip saved by training (load only checkpoints you trust), a .npz policy file, or "
        "'shipped' (the policy shipped for --env)"
    )
    p.add_argument("model", nargs="?", help=what)
    p.add_argument("--model", dest="model_flag", metavar="MODEL", help="same as MODEL")
    p.add_argument("--env", default=None, help="default: from config.json next to the model")
    p.add_argument("--algo", choices=ALGOS, default=None, help="default: read from the model")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env-kwargs", type=_json_dict, default=None)
    p.add_argument(
        "--reset-options",
        type=_json_dict,
        default=None,
        metavar="JSON",
        help="reset options of every episode, e.g. '{\"size_scale\": 1.1}' for a grasp env",
    )
    p.add_argument(
        "--video", default=None, help="MP4 path (needs imageio; MUJOCO_GL=egl without a display)"
    )
    p.add_argument("--stochastic", action="store_true", help="sample actions")
    p.add_argument("--device", choices=("cpu", "auto"), default="cpu")
    p.add_argument("--json", action="store_true", help="print the full report as JSON")
    _add_vecnormalize_arg(p)
    p.set_defaults(func=_cmd_evaluate)
    return p


def _cmd_export(args: argparse.Namespace) -> int:
    from secr_env.training.evaluation import evaluate, run_config
    from secr_env.training.export import export_policy

    if args.test_episodes < 0:
        raise ValueError(f"invalid test_episodes={args.test_episodes}: allowed an integer >= 0")
    if args.test_seed < 0:
        raise ValueError(f"invalid test_seed={args.test_seed}: allowed an integer >= 0")
    model = Path(args.model)
    if model.suffix != ".zip":
        raise ValueError(f"invalid model={args.model!r}: allowed a .zip checkpoint of training")
    if not model.is_file():
        raise ValueError(f"invalid model={args.model!r}: no such checkpoint")
    check_output_path(args.output, "output")
    cfg = run_config(args.model).get("args", {})
    env_id = args.env or cfg.get("env")
    env_kwargs = args.env_kwargs if args.env_kwargs is not None else cfg.get("env_kwargs") or {}
    if not env_id:
        raise ValueError("no --env given and no config.json next to the model")
    meta = {"env_id": env_id, "env_kwargs": env_kwargs, "source": Path(args.model).name}
    actor = export_policy(args.model, args.output, meta, vecnormalize=args.vecnormalize)
    if args.test_episodes > 0:
        # Recorded so that a test can re-run exactly these episodes (see tests).
        r = evaluate(args.output, env_id, episodes=args.test_episodes, seed=args.test_seed)
        actor = actor.with_metadata(
            test_seeds={
                "seed": args.test_seed,
                "episodes": args.test_episodes,
                "success_rate": r["success_rate"],
                "mean_return": r["mean_return"],
            }
        )
        actor.save(args.output)
    print(json.dumps(actor.metadata, indent=2))
    return 0


def add_export_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    """Register ``export``: an SB3 checkpoint to a NumPy policy file (no torch needed to run)."""
    p = subparsers.add_parser(
        "export",
        help="export a trained policy to a NumPy .npz file",
        description=f"Export a trained policy to a NumPy .npz file. {TRUST_NOTE}.",
    )
    p.add_argument("model", help="a .zip saved by training (load only checkpoints you trust)")
    p.add_argument("output", help="the .npz to write (atomically)")
    p.add_argument("--env", default=None, help="default: from config.json next to the model")
    p.add_argument("--env-kwargs", type=_json_dict, default=None)
    p.add_argument(
        "--test-episodes",
        type=int,
        default=20,
        help="run this many episodes of the exported policy and record the success rate",
    )
    p.add_argument("--test-seed", type=int, default=1000, help="seed of the first test episode")
    _add_vecnormalize_arg(p)
    p.set_defaults(func=_cmd_export)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``train.py``: the ``train`` command's arguments, without a sub-command (same errors as
    ``secr-env train``: one line ``secr-env: error: ...``, exit status 2)."""
    parser = ArgumentParser(prog=f"{PROG} train", description="Train a policy on secr_env.")
    _add_train_args(parser)
    parser.set_defaults(func=_cmd_train)
    return run_command(parser, parser.parse_args(argv))
