"""Plot evaluation success rate and mean return against timesteps from ``evaluations.npz``.

Run: ``python benchmarks/plot_learning_curve.py RUN_DIR [RUN_DIR ...] -o curve.png
[--labels A B ...] [--title T]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from secr_env._io import atomic_path  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--labels", nargs="+", help="one legend label per run (default: names)")
    parser.add_argument("--title", default=None)
    args = parser.parse_args()
    if args.labels and len(args.labels) != len(args.runs):
        parser.error("--labels needs one label per run")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.4), dpi=100)
    paths = [Path(run).resolve() for run in args.runs]
    names = [p.name for p in paths]
    # runs of one id and seed share a name: then their parent tells them apart
    defaults = [p.name if names.count(p.name) == 1 else f"{p.parent.name}/{p.name}" for p in paths]
    for i, path in enumerate(paths):
        d = np.load(path / "evaluations.npz")
        label = args.labels[i] if args.labels else defaults[i]
        ax1.plot(d["timesteps"], d["success_rate"], marker="o", label=label)
        ax2.plot(d["timesteps"], d["mean_reward"], marker="o", label=label)
    ax1.set(xlabel="timesteps", ylabel="evaluation success rate", ylim=(-0.02, 1.02))
    ax2.set(xlabel="timesteps", ylabel="evaluation mean return")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1e3:.0f}k"))
    ax1.legend(fontsize=8)
    if args.title:
        fig.suptitle(args.title, fontsize=10)
    fig.tight_layout()
    with atomic_path(args.output) as tmp:
        fig.savefig(tmp, format="png")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
