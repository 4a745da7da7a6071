"""Command line: ``secr-env model|demo|view|mjcf|validate|train|evaluate|export|sweep``.

Every command follows one error convention: a user error (a bad argument or value, a missing or
invalid file, a missing optional dependency) is one line ``secr-env: error: MESSAGE`` on stderr
and exit status 2, reported before any long work starts. :class:`ArgumentParser` prints that
line for argparse's own errors (in every sub-command and in ``train.py``) and
:func:`run_command` for the :data:`USER_ERRORS` a command raises.
"""

from __future__ import annotations

import argparse
import json
import sys
import typing
from collections.abc import Sequence
from typing import Any, NoReturn, Protocol

from secr_env.model.params import PRESETS, RobotParams

#: The program name in every error line, whichever parser or entry point reports it.
PROG = "secr-env"
#: Exceptions a command raises for a user error (reported as one line, exit status 2).
USER_ERRORS: tuple[type[Exception], ...] = (
    ValueError,
    FileNotFoundError,
    NotImplementedError,
    ImportError,
)


class ArgumentParser(argparse.ArgumentParser):
    """An ``argparse.ArgumentParser`` whose :meth:`error` prints the one line
    ``secr-env: error: MESSAGE`` on stderr and exits with status 2.

    Sub-parsers made by :meth:`add_subparsers` are of this class too, so a sub-command's error
    has the same prefix (not ``secr-env train: error:``).
    """

    def error(self, message: str) -> NoReturn:
        """Report a user error: one line on stderr, exit status 2."""
        self.exit(2, f"{PROG}: error: {' '.join(str(message).splitlines())}\n")


class SubParsers(Protocol):
    """What ``ArgumentParser.add_subparsers()`` returns, as the ``add_*_parser`` functions use
    it."""

    def add_parser(self, name: str, **kwargs: Any) -> argparse.ArgumentParser: ...


def run_command(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """Run ``args.func(args)`` and return its exit status; a :data:`USER_ERRORS` exception
    becomes ``parser.error(message)`` (one line on stderr, exit status 2)."""
    try:
        return int(args.func(args))
    except USER_ERRORS as exc:
        parser.error(str(exc))


def parse_overrides(items: Sequence[str]) -> dict[str, Any]:
    """Parse ``NAME=VALUE`` strings into typed :class:`RobotParams` overrides.

    Raises ``ValueError`` for an unknown name or a value of the wrong type.
    """
    hints = typing.get_type_hints(RobotParams)
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set expects NAME=VALUE, got {item!r}")
        name, raw = (s.strip() for s in item.split("=", 1))
        if name not in hints or name.startswith("_"):
            allowed = sorted(h for h in hints if not h.startswith("_"))
            raise ValueError(f"unknown robot parameter {name!r}; allowed: {allowed}")
        kind = hints[name]
        try:
            if kind is bool:
                if raw.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(raw)
                out[name] = raw.lower() in ("true", "1", "yes")
            elif kind is int:
                out[name] = int(raw)
            elif kind is float:
                out[name] = float(raw)
            else:
                out[name] = raw
        except ValueError:
            raise ValueError(f"invalid value for {name}: {raw!r} is not a {kind}") from None
    return out


def _cmd_model(args: argparse.Namespace) -> int:
    from secr_env._io import check_output_path, write_text_atomic
    from secr_env.model import build_scene_spec, preset
    from secr_env.model.summary import format_summary, summarize

    params = preset(args.variant, **parse_overrides(args.set))
    if args.output:
        check_output_path(args.output, "--output")
    spec = build_scene_spec(params)
    model = spec.compile()
    xml = spec.to_xml()
    if args.output:
        write_text_atomic(args.output, xml)
    summary = summarize(params, model)
    if args.output:
        summary["output"] = str(args.output)
    if args.json:
        print(json.dumps(summary, indent=2, sort_keys=True))
    else:
        print(format_summary(summary))
        if args.output:
            print(f"wrote {args.output}")
    return 0


def _cmd_mjcf(args: argparse.Namespace) -> int:
    from secr_env.model.standalone import write_standalone

    if args.out is not None:
        from secr_env._io import check_output_dir

        check_output_dir(args.out, "--out")
    for path in write_standalone(args.out):
        print(f"wrote {path}")
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from secr_env.envs.base import has_display
    from secr_env.model import build_model, preset

    params = preset(args.variant, **parse_overrides(args.set))  # checked first
    if not has_display():
        raise ValueError(
            "secr-env view opens MuJoCo's interactive viewer and needs a display (DISPLAY is "
            "not set); headless, write a video with 'secr-env demo ... --video F.mp4'"
        )
    import time

    import mujoco
    from mujoco import viewer as mujoco_viewer

    from secr_env.sim import RobotIndex

    model = build_model(params)
    data = mujoco.MjData(model)
    idx = RobotIndex.from_model(model, params)
    # MuJoCo's own viewer; its Control panel's sliders set the servos (ctrl of the first
    # pole, rad). Each servo's second pole follows its first, as the environments write them.
    with mujoco_viewer.launch_passive(model, data) as viewer:
        while viewer.is_running():
            start = time.perf_counter()
            idx.write_servo_ctrl(data.ctrl, data.ctrl[idx.actuator].copy())
            mujoco.mj_step(model, data)
            viewer.sync()
            time.sleep(max(0.0, model.opt.timestep - (time.perf_counter() - start)))
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from secr_env.demo import run_demo

    metrics = run_demo(
        args.demo,
        args.variant,
        obj=args.object,
        seed=args.seed,
        video=args.video,
        json_path=args.json,
        width=args.width,
        height=args.height,
        camera=args.camera,
        progress=not args.no_progress,
        policy=args.policy,
    )
    print(json.dumps(metrics, indent=2))
    return 0


def build_parser() -> ArgumentParser:
    """The ``secr-env`` parser with every sub-command (``args.func`` runs the command)."""
    parser = ArgumentParser(
        prog=PROG,
        description="Rolling-disk continuum robots (SECR, CCECR) in MuJoCo: generate, simulate, "
        "validate against the paper's closed forms, train and evaluate grasping policies, and "
        "run design studies. 'secr-env COMMAND --help' for one command's options.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    m = sub.add_parser("model", help="generate a robot scene as MJCF and print its summary")
    m.add_argument("--variant", choices=sorted(PRESETS), default="secr")
    m.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a RobotParams field (repeatable), e.g. --set n_disks=12",
    )
    m.add_argument("-o", "--output", help="MJCF file to write (atomically)")
    m.add_argument("--json", action="store_true", help="print the summary as JSON")
    m.set_defaults(func=_cmd_model)

    from secr_env.demo import DEMOS
    from secr_env.tasks.grasp import OBJECTS

    d = sub.add_parser(
        "demo", help="run a demo episode (scripted or the shipped policy), print its metrics"
    )
    d.add_argument("demo", choices=DEMOS)
    d.add_argument("--variant", choices=["secr", "ccecr"], default="secr")
    d.add_argument("--object", choices=OBJECTS, default="cylinder", help="grasp demo object")
    d.add_argument("--seed", type=int, default=0)
    d.add_argument(
        "--policy",
        choices=["scripted", "trained"],
        default="scripted",
        help="scripted command profile, or the trained policy shipped with the package",
    )
    d.add_argument("--video", help="MP4 file to write (needs MUJOCO_GL=egl headless)")
    d.add_argument("--json", help="file to write the metrics to")
    d.add_argument("--width", type=int, default=480)
    d.add_argument("--height", type=int, default=480)
    d.add_argument("--camera", default="side_view")
    d.add_argument("--no-progress", action="store_true", help="no progress bar")
    d.set_defaults(func=_cmd_demo)

    w = sub.add_parser(
        "view",
        help="open MuJoCo's interactive viewer on a preset (servo sliders; needs a display)",
    )
    w.add_argument("--variant", choices=sorted(PRESETS), default="secr")
    w.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    w.set_defaults(func=_cmd_view)

    j = sub.add_parser(
        "mjcf",
        help="write the presets' standalone MJCF (robot alone and in its scene)",
        description="Regenerate the standalone MJCF of every preset (secr_env/mjcf/ by "
        "default): plain files that MuJoCo loads without secr-env.",
    )
    j.add_argument("--out", default=None, metavar="DIR", help="default: the package's mjcf/")
    j.set_defaults(func=_cmd_mjcf)

    from secr_env.analysis.validate import add_validate_parser

    add_validate_parser(sub)

    from secr_env.training.cli import add_evaluate_parser, add_export_parser, add_train_parser

    add_train_parser(sub)
    add_evaluate_parser(sub)
    add_export_parser(sub)

    from secr_env.studies.cli import add_sweep_parser

    add_sweep_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """``secr-env``: the command's exit status (a user error exits with status 2, see the
    module docstring)."""
    parser = build_parser()
    return run_command(parser, parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
