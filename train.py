"""Train a policy: ``python train.py --env SECR-Bend-v0 --algo ppo`` (see ``--help``)."""

from secr_env.training.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
