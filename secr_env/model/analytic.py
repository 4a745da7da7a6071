"""Closed-form kinematics of a chain of rolling disks (the paper's section II, eqs. 1-19).

Pure numpy. Planar quantities use the bending plane's coordinates ``(lateral, axial)``:
column 0 is the lateral coordinate (positive towards the side the chain bends to), column 1
the coordinate along the straight robot's axis. A positive rolling angle bends the chain towards
+lateral. Internally a point is the complex number ``axial + 1j * lateral``, so that the paper's
counter-clockwise rotation ``exp(1j * psi)`` is a positive rolling angle.

Conventions shared with the MuJoCo generator (``secr_env.model.generator``):

* disk ``n`` (0-based) has rolling radius ``r_n``; the base disk's centre is ``C_0``;
* joint ``j`` connects disk ``j`` and disk ``j + 1`` with total rolling angle ``theta_j``
  (the rotation of disk ``j + 1`` relative to disk ``j``);
* under pure rolling the line of centres turns by ``alpha_j = theta_j r_{j+1} / (r_j + r_{j+1})``
  relative to disk ``j`` (the contact point travels the same arc on both disks), so with equal
  angles the step vector turns by exactly ``psi = theta`` from one joint to the next (eq. 2).
"""

from __future__ import annotations

from typing import TypedDict, Unpack

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def _as_complex(points: ArrayLike) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    return p[..., 1] + 1j * p[..., 0]


def _as_planar(z: np.ndarray) -> FloatArray:
    return np.stack([z.imag, z.real], axis=-1)


def geometric_radii(r0: float, k: float, n_disks: int) -> FloatArray:
    """Radii ``r_n = r_0 k**n`` of ``n_disks`` disks, m, shape (n_disks,)."""
    return r0 * k ** np.arange(n_disks, dtype=float)


def center_distances(radii: ArrayLike) -> FloatArray:
    """Centre distances ``d_n = r_n + r_{n+1}`` of tangent disks (eq. 1), m, shape (N-1,)."""
    r = np.asarray(radii, dtype=float)
    return r[:-1] + r[1:]


def chain_centers(
    radii: ArrayLike,
    theta: ArrayLike,
    *,
    base_center: ArrayLike = (0.0, 0.0),
    distances: ArrayLike | None = None,
) -> FloatArray:
    """Disk centres of a planar rolling chain by iterating the step vectors (eqs. 1-2).

    Args:
        radii: rolling radius of each disk, m, shape (N,).
        theta: total rolling angle of each joint, rad, shape (N-1,) or a scalar (equal angles).
        base_center: centre of disk 0 in ``(lateral, axial)`` coordinates, m, shape (2,).
        distances: centre distances, m, shape (N-1,); default ``r_n + r_{n+1}`` (a contracted
            joint has a shorter distance but keeps its rolling ratio).

    Returns:
        Centres ``(lateral, axial)``, m, shape (N, 2). Disk 0 is upright (its axis along +axial).
    """
    r = np.asarray(radii, dtype=float)
    th = np.broadcast_to(np.asarray(theta, dtype=float), (r.size - 1,))
    d = center_distances(r) if distances is None else np.asarray(distances, dtype=float)
    z = np.empty(r.size, dtype=complex)
    z[0] = _as_complex(base_center)
    orientation = 0.0
    for j in range(r.size - 1):
        alpha = th[j] * r[j + 1] / (r[j] + r[j + 1])
        z[j + 1] = z[j] + d[j] * np.exp(1j * (orientation + alpha))
        orientation += th[j]
    return _as_planar(z)


def disk_orientations(theta: ArrayLike, n_disks: int) -> FloatArray:
    """Absolute rotation of every disk in the bending plane, rad, shape (n_disks,)."""
    th = np.broadcast_to(np.asarray(theta, dtype=float), (n_disks - 1,))
    return np.concatenate([[0.0], np.cumsum(th)])


def first_step(r0: float, k: float, psi: float) -> complex:
    """Step vector ``s_1 = C_1 - C_0`` (complex) of an equal-angle chain, m."""
    alpha = psi * k / (1.0 + k)
    return r0 * (1.0 + k) * np.exp(1j * alpha)


def closed_form_centers(z1: complex, s1: complex, k: float, psi: float, n_disks: int) -> FloatArray:
    """Centres from the geometric sum of eq. (5), ``(lateral, axial)``, m, shape (n_disks,2).

    ``z_n = z_1 + s_1 (1 - q**(n-1)) / (1 - q)`` with ``q = k exp(i psi)``; for ``q == 1``
    (k = 1, psi = 0: a straight chain) the sum is ``(n-1) s_1``.
    """
    q = k * np.exp(1j * psi)
    n = np.arange(n_disks)
    if abs(1.0 - q) < 1e-15:
        z = z1 + s1 * n
    else:
        z = z1 + s1 * (1.0 - q**n) / (1.0 - q)
    return _as_planar(np.asarray(z, dtype=complex))


def limit_point(z1: complex, s1: complex, k: float, psi: float) -> FloatArray:
    """Limit point ``z_inf = z_1 + s_1 / (1 - k e^{i psi})`` (eq. 6), ``(lateral, axial)``, m.

    Defined for ``0 < k < 1`` (or k = 1 with psi != 0 mod 2 pi, where it is not a limit but
    the same expression; use :func:`circle_center` for that case).
    """
    q = k * np.exp(1j * psi)
    if abs(1.0 - q) < 1e-15:
        raise ValueError(f"limit_point undefined for k={k}, psi={psi}: the chain is straight")
    return _as_planar(np.asarray(z1 + s1 / (1.0 - q)))


def polar_about(points: ArrayLike, center: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Polar radius and unwrapped angle of points about a centre (eq. 8).

    ``rho_n = |z_inf - z_n|`` and ``theta_n = arg(z_inf - z_n)`` (unwrapped along the points).
    Returns ``(rho, theta)`` in m and rad, each shape (N,).
    """
    w = _as_complex(center) - _as_complex(points)
    return np.abs(w), np.unwrap(np.angle(w))


def spiral_parameters(z1: complex, s1: complex, k: float, psi: float) -> dict[str, float]:
    """Log-spiral parameters of an equal-angle chain (eqs. 9-11).

    Returns ``rho1`` (m) and ``theta1`` (rad) of the first centre about the limit point,
    the growth rate ``b = ln(k) / psi`` (per rad) and ``rho0 = rho1 exp(-b theta1)`` (m), so that
    ``rho = rho0 exp(b theta)``.
    """
    if not 0.0 < k < 1.0:
        raise ValueError(f"invalid k={k}: a log spiral needs 0 < k < 1")
    if psi == 0.0:
        raise ValueError("invalid psi=0: a straight chain has no spiral")
    w = s1 / (1.0 - k * np.exp(1j * psi))  # z_inf - z_1, eq. (7) with n = 1
    b = float(np.log(k) / psi)
    rho1 = float(abs(w))
    theta1 = float(np.angle(w))
    return {"rho1": rho1, "theta1": theta1, "b": b, "rho0": rho1 * float(np.exp(-b * theta1))}


def circle_center(c_n: ArrayLike, c_next: ArrayLike, psi: float) -> FloatArray:
    """Fixed point ``P = (I - R(psi))^-1 (C_{n+1} - R(psi) C_n)`` of eq. (16), m, shape (2,)."""
    if abs(np.sin(psi / 2.0)) < 1e-15:
        raise ValueError(f"invalid psi={psi}: I - R(psi) is singular for psi = 0 mod 2 pi")
    rot = np.exp(1j * psi)
    p = (_as_complex(c_next) - rot * _as_complex(c_n)) / (1.0 - rot)
    return _as_planar(np.asarray(p))


def circle_radius(d: float, psi: float) -> float:
    """Radius ``R_c = d / (2 |sin(psi / 2)|)`` of the circle of centres (eq. 19), m."""
    s = abs(np.sin(psi / 2.0))
    if s < 1e-15:
        raise ValueError(f"invalid psi={psi}: a straight chain has no circle")
    return float(d / (2.0 * s))


def tendon_sites(
    radii: ArrayLike,
    offsets: ArrayLike,
    theta: ArrayLike,
    *,
    azimuth: float = 0.0,
    plane_azimuth: float = 0.0,
    distances: ArrayLike | None = None,
) -> FloatArray:
    """Tendon-hole positions at every disk's centre plane for a chain bent in one plane.

    Args:
        radii: rolling radii, m, shape (N,).
        offsets: distance of the hole from the tube axis at every disk, m, shape (N,).
        theta: total rolling angle of each joint, rad, shape (N-1,) or scalar.
        azimuth: azimuth of the tendon about the tube axis, rad.
        plane_azimuth: azimuth of the bending plane (direction the chain bends to), rad.
        distances: centre distances, m (see :func:`chain_centers`).

    Returns:
        Positions ``(lateral, axial, out_of_plane)``, m, shape (N, 3).
    """
    e = np.asarray(offsets, dtype=float)
    centres = chain_centers(radii, theta, distances=distances)
    phi = disk_orientations(theta, e.size)
    lateral = e * np.cos(azimuth - plane_azimuth)
    normal = e * np.sin(azimuth - plane_azimuth)
    u = centres[:, 0] + lateral * np.cos(phi)
    w = centres[:, 1] - lateral * np.sin(phi)
    return np.stack([u, w, normal], axis=1)


def tendon_length(
    radii: ArrayLike,
    offsets: ArrayLike,
    theta: ArrayLike,
    *,
    azimuth: float = 0.0,
    plane_azimuth: float = 0.0,
    first: int = 0,
    last: int | None = None,
    distances: ArrayLike | None = None,
) -> float:
    """Length of a tendon running straight between the holes of disks ``first..last``, m.

    The tendon spans a straight segment across every notch, so across one joint with k = 1 its
    length is ``d - 2 e sin(theta / 2)`` (``e`` the in-plane offset) rather than ``d - e theta``.
    """
    p = tendon_sites(
        radii, offsets, theta, azimuth=azimuth, plane_azimuth=plane_azimuth, distances=distances
    )
    stop = p.shape[0] - 1 if last is None else last
    seg = np.diff(p[first : stop + 1], axis=0)
    return float(np.linalg.norm(seg, axis=1).sum())


class _TendonOptions(TypedDict, total=False):
    """The keyword arguments of :func:`tendon_length`."""

    azimuth: float
    plane_azimuth: float
    first: int
    last: int | None
    distances: ArrayLike | None


def tendon_length_change(
    radii: ArrayLike,
    offsets: ArrayLike,
    theta: ArrayLike,
    **kwargs: Unpack[_TendonOptions],
) -> float:
    """Tendon length at rolling angles ``theta`` minus its straight length, m (negative = pull).

    Accepts the keyword arguments of :func:`tendon_length`.
    """
    n = np.asarray(radii).size
    return tendon_length(radii, offsets, theta, **kwargs) - tendon_length(
        radii, offsets, np.zeros(n - 1), **kwargs
    )
