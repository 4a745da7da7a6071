"""The bending-plane frame of a validation run and the backbone geometry measured in it.

Contract: :class:`BendingPlane` has its origin at the robot's base face, ``axial`` along the
straight robot's axis (towards the tip), ``lateral`` towards the bending tendon (its azimuth about
the axis) and ``out = lateral x axial`` completing a right-handed frame; its maps keep the unit of
their input. :func:`joint_rotations` splits the relative rotation of consecutive disks in that
frame (rad); :func:`distance_from_base` is each disk centre's distance from the base face along
the backbone (m). These are the coordinates of every ``*_plane_mm`` field of the report. Numpy
and scipy only.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["BendingPlane", "distance_from_base", "joint_rotations"]


class BendingPlane:
    """Bending-plane frame: origin at the base face, (lateral, axial, out) unit vectors.

    Args:
        origin: base-face centre in the world frame, (3,), m.
        rot: world rotation of the robot base, (3, 3); its z axis is the straight robot's axis.
        azimuth: bending tendon azimuth about that axis from the base's x axis, rad.
    """

    def __init__(self, origin: np.ndarray, rot: np.ndarray, azimuth: float) -> None:
        self.origin = np.asarray(origin, dtype=float)
        self.lateral = rot @ np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
        self.axial = rot @ np.array([0.0, 0.0, 1.0])
        self.out = np.cross(self.lateral, self.axial)
        self.matrix = np.vstack([self.lateral, self.axial, self.out])

    def to_plane(self, world: np.ndarray) -> np.ndarray:
        """World points (M, 3) -> (lateral, axial, out) (M, 3), same unit."""
        return (np.asarray(world, dtype=float) - self.origin) @ self.matrix.T

    def to_world(self, lateral_axial: np.ndarray) -> np.ndarray:
        """In-plane (lateral, axial) points (M, 2) -> world (M, 3)."""
        la = np.asarray(lateral_axial, dtype=float)
        return self.origin + la[:, :1] * self.lateral + la[:, 1:2] * self.axial


def joint_rotations(
    rotations: np.ndarray, frame: BendingPlane
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rotation of disk j + 1 relative to disk j, split in the bending-plane frame, rad, (J,) x 3.

    ``rotations`` are the world rotation matrices of the N disks, (N, 3, 3), base to tip (an
    average of rotations is accepted: the nearest rotation is used). Returns the components of
    the relative rotation vector (world frame) about the axis that turns ``axial`` towards
    ``lateral`` (the in-plane rolling angle: positive bends towards the tendon), about the axis
    that turns ``axial`` towards ``out`` (out-of-plane rolling) and about ``axial`` (twist). In the
    notch plane the first equals the hinge sum ``alpha + beta`` of
    :meth:`RobotIndex.rolling_angles`; elsewhere it avoids the second-order error of projecting the
    two Cardan hinge angles onto the plane.
    """
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_matrix(np.asarray(rotations, dtype=float))
    rel = rot[1:] * rot[:-1].inv()  # world-frame rotation taking disk j onto disk j + 1
    w = rel.as_rotvec()
    in_plane_axis = np.cross(frame.axial, frame.lateral)
    out_axis = np.cross(frame.axial, frame.out)
    return w @ in_plane_axis, w @ out_axis, w @ frame.axial


def distance_from_base(centres: np.ndarray, r0: float) -> np.ndarray:
    """Distance of each disk centre (N, 3), m, from the base face along the backbone, (N,), m.

    From the base face to the centre of disk 0 is its rolling radius ``r0`` (m); from there the
    polyline through the centres.
    """
    seg = np.linalg.norm(np.diff(centres, axis=0), axis=1)
    return r0 + np.concatenate([[0.0], np.cumsum(seg)])
