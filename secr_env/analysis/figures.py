"""Figures of a shape-validation report, like the paper's Figs. 4-6 (matplotlib, Agg, PNG).

Everything is drawn from the report dict (:func:`secr_env.analysis.validate.run_validation`,
or a ``report.json`` read back), in the bending plane: horizontal = ``lateral`` (towards the
bending tendon), vertical = minus ``axial`` (the robot hangs tip-down from its mount, base face at
the origin). Matplotlib is imported when a figure is made, never at import time, and only through
its object-oriented API with the Agg canvas (no pyplot, no global backend switch).

* ``bending.png`` -- the bent robot: rolling circles of every disk and the line of centres, one
  colour per frame (paper Figs. 4/5(a,d), 6(a,d));
* ``axis_curves.png`` -- disk centres with the fitted spiral or circle of every frame, and the
  closed-form rolling-disk prediction from the measured joint angles (Figs. 4/5(b,e));
* ``deviation.png`` -- deviation from the fitted curve against distance from the base, one line
  per frame and the average across frames (Figs. 4/5(c,f)).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from secr_env._io import atomic_path

__all__ = ["FIGURE_NAMES", "make_figures", "plot_axis_curves", "plot_bending", "plot_deviation"]

FIGURE_NAMES = ("bending.png", "axis_curves.png", "deviation.png")
_DPI = 120


def _new_figure(width: float = 6.4, height: float = 5.6) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=_DPI)
    FigureCanvasAgg(fig)
    return fig


def _colours(n: int) -> list[Any]:
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(0.85 * i / max(n - 1, 1)) for i in range(n)]


def _title(report: Mapping[str, Any]) -> str:
    c = report["case"]
    return (
        f"{c['variant'].upper()}, plane {c['plane_angle_deg']:g} deg, contraction "
        f"{c['contraction']}, {c['stiffness']} law, gravity {'on' if c['gravity'] else 'off'}"
    )


def _xy(points_mm: Any) -> tuple[np.ndarray, np.ndarray]:
    """(lateral, axial[, out]) mm -> plot coordinates (lateral, -axial)."""
    p = np.asarray(points_mm, dtype=float)
    return p[:, 0], -p[:, 1]


def _save(fig: Any, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    return path


def _frame_label(f: Mapping[str, Any]) -> str:
    label = f"{f['tendon_displacement_mm']:.1f} mm"
    return label if f["settled"] else label + " (unsettled)"


def plot_bending(report: Mapping[str, Any], path: str | Path) -> Path:
    """Bent robot per frame: rolling circles, tube outline and line of centres."""
    from matplotlib.patches import Circle, Polygon

    frames = report["frames"]
    radii = np.asarray(report["robot"]["rolling_radii_mm"])
    outer = np.asarray(report["robot"]["outer_radii_mm"])
    fig = _new_figure()
    ax = fig.add_subplot()
    for f, col in zip(frames, _colours(len(frames)), strict=True):
        x, y = _xy(f["centers_plane_mm"])
        for xi, yi, r, ro, ang in zip(x, y, radii, outer, f["disk_angle_rad"], strict=True):
            ax.add_patch(Circle((xi, yi), r, fill=False, lw=0.6, ec=col, alpha=0.8))
            # Tube section: 2 outer radii wide, 1.6 rolling radii tall, along the disk's axis.
            a = np.array([math.sin(ang), -math.cos(ang)])  # tube axis in plot coordinates
            n = np.array([-a[1], a[0]])
            c = np.array([xi, yi])
            signs = ((1, 1), (1, -1), (-1, -1), (-1, 1))
            corners = [c + sa * 0.8 * r * a + sn * ro * n for sa, sn in signs]
            ax.add_patch(Polygon(corners, closed=True, fill=False, lw=0.4, ec=col, alpha=0.5))
        ax.plot(x, y, "o-", color=col, ms=3, lw=1.2, label=_frame_label(f))
    ax.axhline(0.0, color="0.3", lw=1.5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("lateral (mm)")
    ax.set_ylabel("height relative to the base face (mm)")
    ax.set_title(_title(report), fontsize=8)
    ax.legend(title="tendon displacement", fontsize=7, title_fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return _save(fig, Path(path))


def plot_axis_curves(report: Mapping[str, Any], path: str | Path) -> Path:
    """Disk centres and fitted curve per frame, with the closed-form rolling-disk prediction."""
    frames = report["frames"]
    spiral = report["case"]["curve"] == "log_spiral"
    fig = _new_figure()
    ax = fig.add_subplot()
    for i, (f, col) in enumerate(zip(frames, _colours(len(frames)), strict=True)):
        x, y = _xy(f["centers_plane_mm"])
        cx, cy = _xy(f["fit"]["curve_plane_mm"])
        px, py = _xy(f["analytic"]["centers_plane_mm"])
        first = i == 0
        fit_name = "fitted log spiral" if spiral else "fitted circle (least squares)"
        ax.plot(cx, cy, "-", color=col, lw=1.2, label=fit_name if first else None)
        ax.plot(
            px,
            py,
            "x--",
            color=col,
            lw=0.7,
            ms=5,
            alpha=0.8,
            label="rolling-disk prediction (measured angles)" if first else None,
        )
        ax.plot(x, y, "o", color=col, ms=4, mfc="none", label=f"disk centres, {_frame_label(f)}")
    ax.axhline(0.0, color="0.3", lw=1.5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("lateral (mm)")
    ax.set_ylabel("height relative to the base face (mm)")
    ax.set_title(_title(report), fontsize=8)
    ax.legend(fontsize=6, loc="best")
    ax.grid(alpha=0.3)
    return _save(fig, Path(path))


def plot_deviation(report: Mapping[str, Any], path: str | Path) -> Path:
    """Deviation from the fitted curve against distance from the base, per frame and average."""
    frames = report["frames"]
    fig = _new_figure(6.4, 4.2)
    ax = fig.add_subplot()
    for f, col in zip(frames, _colours(len(frames)), strict=True):
        ax.plot(
            f["distance_from_base_mm"],
            f["fit"]["deviation_mm"],
            "o-",
            color=col,
            ms=3,
            lw=1.0,
            label=_frame_label(f),
        )
    prof = report["profile"]
    avg = report["averages"]
    ax.plot(
        prof["distance_from_base_mm"],
        prof["mean_deviation_mm"],
        "k-",
        lw=2.5,
        label=f"average (mean {avg['mean_deviation_mm']:.2f} mm)",
    )
    ax.set_xlabel("distance from the base (mm)")
    ax.set_ylabel("deviation from the fitted curve (mm)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(_title(report), fontsize=8)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return _save(fig, Path(path))


def make_figures(report: Mapping[str, Any], out_dir: str | Path) -> list[Path]:
    """Write the three PNGs of :data:`FIGURE_NAMES` into ``out_dir`` (atomically); their paths."""
    out = Path(out_dir)
    return [
        plot_bending(report, out / FIGURE_NAMES[0]),
        plot_axis_curves(report, out / FIGURE_NAMES[1]),
        plot_deviation(report, out / FIGURE_NAMES[2]),
    ]
