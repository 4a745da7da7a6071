"""Figures of a sweep table (``results.csv``): grasp envelope, payload, curl order.

Which figures a table gets depends on what it varies: ``in.size_scale`` gives the envelope
(held fraction over seeds against object size, one curve per robot and object), ``in.mass_scale``
the payload bars (the heaviest object held in every seed, as a multiple of the robot's mass),
a curl study over ``in.robot.k`` the curl order (the first joint to close against k), and a
grasp table that varies exactly two numeric inputs a heat map of the held fraction over them.
Needs matplotlib (the ``plots`` extra).
"""

from __future__ import annotations

import csv
import os
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from secr_env._io import atomic_path


def read_table(path: str | os.PathLike[str]) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _ok(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [r for r in rows if r["status"] == "ok"]


def _varies(rows: list[dict[str, str]], column: str) -> bool:
    return column in (rows[0] if rows else {}) and len({r[column] for r in rows}) > 1


def object_size_mm(row: dict[str, str]) -> float:
    """The object's size for the envelope axis, mm: a cylinder's radius, else its extent along
    world x (the direction the arm wraps across)."""
    half_x = float(row["out.object_half_x_m"])
    return 1000.0 * (half_x if row.get("in.object") == "cylinder" else 2.0 * half_x)


def _group(rows: list[dict[str, str]], axis: str) -> Any:
    """A function giving a row's curve: (variant, object, then the values of every other input
    the table varies, in column order), leaving out ``axis`` and the seed."""
    others = [
        k
        for k in (rows[0] if rows else {})
        if k.startswith("in.")
        and k not in (axis, "in.seed", "in.variant", "in.object")
        and _varies(rows, k)
    ]

    def key(r: dict[str, str]) -> tuple[str, ...]:
        head = (r.get("in.variant", "secr"), r.get("in.object", "cylinder"))
        return head + tuple(r[k] for k in others)

    return key


def envelope(rows: list[dict[str, str]]) -> dict[tuple[str, ...], list[tuple[float, float, int]]]:
    """Curve -> [(size mm, held fraction, seeds)] sorted by size; a curve is (variant, object,
    then the value of every other varied input, e.g. the controller)."""
    curve = _group(rows, "in.size_scale")
    groups: dict[tuple[tuple[str, ...], float], list[bool]] = defaultdict(list)
    for r in _ok(rows):
        groups[(curve(r), object_size_mm(r))].append(r["out.held"] == "True")
    out: dict[tuple[str, ...], list[tuple[float, float, int]]] = defaultdict(list)
    for (key, size), held in sorted(groups.items()):
        out[key].append((size, sum(held) / len(held), len(held)))
    return dict(out)


def payload(rows: list[dict[str, str]]) -> dict[tuple[str, ...], dict[str, Any]]:
    """Curve (as in :func:`envelope`) -> the heaviest mass ratio held in every seed, with the
    failure mode of the lightest object that was not held in some seed."""
    curve = _group(rows, "in.mass_scale")
    groups: dict[tuple[str, ...], dict[float, list[dict[str, str]]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for r in _ok(rows):
        groups[curve(r)][float(r["out.mass_ratio"])].append(r)
    out = {}
    for key, by_ratio in groups.items():
        best, failure = 0.0, "none (held at every mass)"
        for ratio in sorted(by_ratio):
            cell = by_ratio[ratio]
            if all(r["out.held"] == "True" for r in cell):
                best = ratio
            else:
                modes = sorted({r["out.failure"] for r in cell if r["out.held"] != "True"})
                failure = f"{'/'.join(modes)} at {ratio:.2f}"
                break
        out[key] = {"max_ratio_held": best, "first_failure": failure}
    return out


def write_figures(table: str | os.PathLike[str], out_dir: str | os.PathLike[str]) -> list[Path]:
    """The figures of ``table`` (see the module docstring) as PNG files in ``out_dir``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_table(table)
    written: list[Path] = []

    def save(fig: Any, name: str) -> None:
        path = Path(out_dir) / name
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
        plt.close(fig)
        written.append(path)

    if _varies(rows, "in.size_scale"):
        fig, ax = plt.subplots(figsize=(6, 4))
        for key, pts in envelope(rows).items():
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=" ".join(key))
        ax.set_xscale("log")
        ax.set_xlabel("object size (mm; cylinder radius, else extent along x)")
        ax.set_ylabel("held fraction over seeds")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        save(fig, "envelope.png")
    if _varies(rows, "in.mass_scale"):
        data = payload(rows)
        fig, ax = plt.subplots(figsize=(6, 4))
        labels = ["\n".join(key) for key in data]
        ax.bar(labels, [d["max_ratio_held"] for d in data.values()])
        ax.set_ylabel("heaviest object held / robot mass")
        save(fig, "payload.png")
    if rows and "out.first_closed_joint" in rows[0] and _varies(rows, "in.robot.k"):
        fig, ax = plt.subplots(figsize=(6, 4))
        series: dict[str, list[tuple[float, float]]] = defaultdict(list)
        for r in _ok(rows):
            if r["out.first_closed_joint"] != "":
                law = r.get("in.robot.stiffness_law", "")
                series[law].append((float(r["in.robot.k"]), float(r["out.first_closed_joint"])))
        for law, curve in series.items():
            curve.sort()
            ax.plot([c[0] for c in curve], [c[1] for c in curve], "o-", label=law or "preset law")
        ax.set_xlabel("k (disk radius ratio)")
        ax.set_ylabel("first joint to close (0 = base)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, "curl_order.png")
    pair = _two_varied_numbers(rows)
    if pair is not None and rows and "out.held" in rows[0]:
        (xk, xs), (yk, ys) = pair
        held: dict[tuple[float, float], list[bool]] = defaultdict(list)
        for r in _ok(rows):
            held[(float(r[xk]), float(r[yk]))].append(r["out.held"] == "True")
        grid = np.full((len(ys), len(xs)), np.nan)
        for (x, y), h in held.items():
            grid[ys.index(y), xs.index(x)] = sum(h) / len(h)
        fig, ax = plt.subplots(figsize=(6, 4))
        im = ax.imshow(grid, origin="lower", aspect="auto", vmin=0.0, vmax=1.0, cmap="viridis")
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
        ax.set_xlabel(xk[3:])
        ax.set_ylabel(yk[3:])
        fig.colorbar(im, ax=ax, label="held fraction over seeds")
        save(fig, "heatmap.png")
    return written


def _two_varied_numbers(rows: list[dict[str, str]]) -> Any:
    """The two numeric inputs (other than the seed) that a table varies, each with its sorted
    values, when it varies exactly two and nothing else; else None."""
    if not rows:
        return None
    varied = [k for k in rows[0] if k.startswith("in.") and k != "in.seed" and _varies(rows, k)]
    if len(varied) != 2:
        return None
    out = []
    for k in varied:
        try:
            values = sorted({float(r[k]) for r in rows})
        except ValueError:
            return None
        out.append((k, values))
    return tuple(out)
