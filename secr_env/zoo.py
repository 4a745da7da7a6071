"""Run an rl-baselines3-zoo script with secr-env's environments registered.

``python -m secr_env.zoo SCRIPT [ARGS...]`` imports :mod:`secr_env` (which registers
``SECR-Grasp-v0`` and the other ids with gymnasium) and then runs ``rl_zoo3.SCRIPT`` as
``__main__`` with ``ARGS``. ``rl_zoo3.train`` and ``rl_zoo3.enjoy`` do not need it (they take
``--gym-packages secr_env``); ``rl_zoo3.record_video`` and ``rl_zoo3.record_training`` have no
such flag and look the id up in gymnasium's registry before making an env, so they need it.
Needs the ``zoo`` extra (``pip install 'secr-env[zoo]'``).
"""

from __future__ import annotations

import importlib.util
import runpy
import sys
from collections.abc import Sequence

#: The zoo's scripts this launcher runs (``rl_zoo3.<name>``).
SCRIPTS = ("train", "enjoy", "record_video", "record_training", "benchmark")


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rl_zoo3.<argv[0]>`` with ``argv[1:]``; exit status 2 with one line
    ``secr-env: error: ...`` for an unknown script or a missing rl-zoo3."""
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in SCRIPTS:
        got = args[0] if args else "nothing"
        print(
            f"secr-env: error: python -m secr_env.zoo SCRIPT ...: SCRIPT must be one of "
            f"{list(SCRIPTS)}, got {got!r}",
            file=sys.stderr,
        )
        return 2
    if importlib.util.find_spec("rl_zoo3") is None:
        print(
            "secr-env: error: rl-zoo3 is not installed: pip install 'secr-env[zoo]'",
            file=sys.stderr,
        )
        return 2
    import secr_env  # noqa: F401  (registers the env ids)

    script = args[0]
    sys.argv = [f"rl_zoo3.{script}", *args[1:]]
    try:
        runpy.run_module(f"rl_zoo3.{script}", run_name="__main__", alter_sys=True)
    except SystemExit as exc:  # the zoo's scripts end with sys.exit / argparse errors
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
