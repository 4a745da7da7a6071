"""Diagnostics of a model for the batched backends (no stepping, no measurement)."""

from __future__ import annotations

import mujoco

_MULTICCD_OFF = int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
_CYLINDER = int(mujoco.mjtGeom.mjGEOM_CYLINDER)


def cylinder_multiccd_pairs(model: mujoco.MjModel) -> list[tuple[str, str]]:
    """Cylinder-cylinder geom pairs that MuJoCo Warp 4.0 collides with its multi-contact.

    Pairs of cylinders on different bodies that the collision filters (contype/conaffinity,
    ``<exclude>``) let touch, while multiccd is on (empty when ``mjDSBL_MULTICCD`` is set):
    the pair type whose contacts Warp gets wrong (:class:`WarpBackend`). Cylinders against
    boxes and meshes agree with C MuJoCo with multiccd on or off.
    """
    if model.opt.disableflags & _MULTICCD_OFF:
        return []
    excluded = set(model.exclude_signature.tolist())
    live = [g for g in range(model.ngeom) if model.geom_contype[g] or model.geom_conaffinity[g]]
    pairs = []
    for a_i, a in enumerate(live):
        for b in live[a_i + 1 :]:
            if model.geom_type[a] != _CYLINDER or model.geom_type[b] != _CYLINDER:
                continue
            ba, bb = int(model.geom_bodyid[a]), int(model.geom_bodyid[b])
            if ba == bb or ((min(ba, bb) << 16) + max(ba, bb)) in excluded:
                continue
            if not (
                model.geom_contype[a] & model.geom_conaffinity[b]
                or model.geom_contype[b] & model.geom_conaffinity[a]
            ):
                continue
            pairs.append((model.geom(a).name, model.geom(b).name))
    return pairs
