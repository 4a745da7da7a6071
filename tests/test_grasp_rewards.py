"""The grasp task's dense reward terms and their geometry, against direct formulas."""

import math
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest

import secr_env  # noqa: F401
from secr_env.policies.scripted import GraspPolicy
from secr_env.tasks.grasp import (
    FULL_WRAP_RAD,
    REACH_SCALE_M,
    REWARD_TERMS,
    SQUEEZE_SCALE_N,
    WRAP_GAP_M,
)

DENSE = {"w_reach": 1.0, "w_wrap": 1.0, "w_motion": 1.0, "w_effort": 1.0, "w_squeeze": 1.0}


@pytest.fixture(scope="module")
def box_env():
    env = gym.make("SECR-Grasp-v0", object="box", randomize=False, **DENSE)
    yield env
    env.close()


def test_arm_gap_of_the_straight_arm_is_the_point_to_box_distance(box_env):
    """At reset the arm hangs straight beside the unrotated box: the gap is, over the disks,
    the smallest distance from a disk centre to the box less the disk's radius (written out
    per axis here, not with the task's array code)."""
    _, info = box_env.reset(seed=0)
    u = box_env.unwrapped
    h = u.objects["box"]
    half = u.model.geom_aabb[h.geom, 3:]
    centre = u.data.xpos[h.body]
    assert np.allclose(u.data.xquat[h.body], [1, 0, 0, 0])
    gaps = []
    for body in u.idx.disk_body:
        c = u.data.xpos[body]
        radius = u.model.geom_size[u.model.body_geomadr[body], 0]
        d = [max(abs(c[i] - centre[i]) - half[i], 0.0) for i in range(3)]
        gaps.append(math.sqrt(sum(x * x for x in d)) - radius)
    expected = max(min(gaps), 0.0)
    assert expected > 0.005  # the arm starts clear of the object
    assert info["arm_gap"] == pytest.approx(expected, abs=1e-12)
    assert info["wrap_angle"] == 0.0  # no disk near the box


def _synthetic_state(angles_rad: np.ndarray, radius_m: float, centre: np.ndarray):
    """Disk centres on a circle of ``radius_m`` about ``centre`` in the x-z plane."""
    pts = centre + radius_m * np.stack(
        [np.cos(angles_rad), np.zeros_like(angles_rad), np.sin(angles_rad)], axis=1
    )
    return pts


@pytest.mark.parametrize("start_deg", [-60.0, 150.0])  # the second crosses atan2's +-pi cut
def test_wrap_angle_is_the_span_of_the_near_disks(box_env, start_deg):
    """Disks on a circle around the object: the wrap angle is the angle between the first
    and the last disk within 5 mm of its box, across the +-pi cut of atan2 too."""
    box_env.reset(seed=0)
    u = box_env.unwrapped
    task = u.task
    ids = np.zeros(1, dtype=int)
    n = len(u.idx.disk_body)
    centre = np.array([0.06, 0.0, 0.40])
    task.half_extents[0] = [0.01, 0.05, 0.01]  # a thin bar along y: the box is nearly a point
    step = math.radians(20.0)
    angles = math.radians(start_deg) + step * np.arange(n)
    radii = u.model.geom_size[u.model.body_geomadr[u.idx.disk_body], 0]
    # The first disks' centres 12 mm + their radius from the bar's axis: their rims lie
    # between 2.1 mm inside (diagonals) and 2 mm outside (along x or z) its box; the rest
    # 60 mm + radius away.
    xpos = np.zeros((1, u.model.nbody, 3))
    near = 6
    for k in range(n):
        dist = radii[k] + (0.012 if k < near else 0.06)
        xpos[0, u.idx.disk_body[k]] = _synthetic_state(angles[k : k + 1], dist, centre)[0]
    s = SimpleNamespace(xpos=xpos)
    gap, wrap = task._arm_geometry(ids, s, centre[None], np.eye(3).reshape(1, 9))
    assert wrap[0] == pytest.approx((near - 1) * step, abs=1e-9)
    assert 0.0 <= gap[0] <= WRAP_GAP_M
    task.half_extents[0] = u.model.geom_aabb[u.objects["box"].geom, 3:]


def test_dense_terms_along_the_scripted_grasp(box_env):
    """Along the scripted box grasp: reach is -min(gap / 0.05 m, 1) and nearly 0 at contact
    (under 1 mm: the gap measures a disk as the sphere of its radius, not as its cylinder);
    wrap is min(angle / pi, 1) and positive while wrapped; motion and effort are penalties in
    [-1, 0]; squeeze is min(contact force / 5 N, 1) before the release and 0 after, and
    positive while the arm presses on the box; the terms sum to the reward."""
    _, info = box_env.reset(seed=1)
    policy = GraspPolicy.for_object("box", "secr")
    touched = wrapped = squeezed = False
    for _ in range(250):
        _, reward, terminated, truncated, info = box_env.step(policy.action_at(info["time"]))
        terms = {k: info[f"reward_{k}"] for k in REWARD_TERMS}
        assert reward == pytest.approx(sum(terms.values()), abs=1e-12)
        assert terms["reach"] == pytest.approx(-min(info["arm_gap"] / REACH_SCALE_M, 1.0))
        assert terms["wrap"] == pytest.approx(min(info["wrap_angle"] / FULL_WRAP_RAD, 1.0))
        assert -1.0 <= terms["motion"] <= 0.0 and -1.0 <= terms["effort"] <= 0.0
        squeeze = 0.0 if info["released"] else min(info["contact_force"] / SQUEEZE_SCALE_N, 1.0)
        assert terms["squeeze"] == pytest.approx(squeeze, abs=1e-12)
        squeezed = squeezed or terms["squeeze"] > 0.5
        if info["contacts"] > 0:
            touched = True
            assert info["arm_gap"] < 1e-3 and terms["reach"] > -0.02
        wrapped = wrapped or info["wrap_angle"] > math.pi / 2
        if terminated or truncated:
            break
    assert touched and wrapped and squeezed and info["is_success"]


def test_dense_term_defaults():
    """reach, wrap and motion are on by default (weights 0.1, 0.2, 0.1), effort and squeeze
    are off."""
    env = gym.make("SECR-Grasp-v0")
    _, info = env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(3, dtype=np.float32))
    assert info["arm_gap"] > 0.0
    assert info["reward_reach"] == pytest.approx(-0.1 * min(info["arm_gap"] / REACH_SCALE_M, 1))
    assert info["reward_effort"] == 0.0 and info["reward_squeeze"] == 0.0
    assert info["reward_wrap"] == 0.0  # nothing near the object yet
    env.close()


def test_negative_dense_weight_is_rejected():
    with pytest.raises(ValueError, match="w_wrap"):
        gym.make("SECR-Grasp-v0", w_wrap=-1.0)


def test_reset_options_place_the_object():
    """``object_offset_m`` moves the start pose by exactly the offset (randomisation off);
    ``object`` picks the episode's object; bad options are clear errors."""
    env = gym.make("SECR-Grasp-v0", randomize=False)
    u = env.unwrapped
    env.reset(seed=0, options={"object": "mouse"})
    base = u.task.start_pos[0].copy()
    assert u.active == "mouse"
    _, info = env.reset(seed=0, options={"object": "mouse", "object_offset_m": [0, 0.01, 0]})
    np.testing.assert_allclose(u.task.start_pos[0] - base, [0.0, 0.01, 0.0], atol=1e-15)
    np.testing.assert_allclose(info["object_pos"], base + [0.0, 0.01, 0.0], atol=1e-12)
    for bad, match in (
        ({"object": "cup"}, "object='cup'"),
        ({"object_offset_m": [0, 0.2, 0]}, "object_offset_m"),
        ({"object_offset_m": [0, np.nan, 0]}, "object_offset_m"),
        ({"target": 1}, "invalid reset option"),
    ):
        with pytest.raises(ValueError, match=match):
            env.reset(seed=0, options=bad)
    env.close()


def test_closed_loop_grasp_steers_towards_the_object():
    """The steered grasp pulls the contraction servo on the object's side by |y| / steer_m of
    its travel (at most all of it) and bends as the open-loop grasp does."""
    from secr_env.policies import ClosedLoopGraspPolicy

    p = ClosedLoopGraspPolicy("secr", steer_m=0.008)
    info = {"time": 1.0, "object": "box", "object_pos": np.array([0.06, 0.004, 0.4])}
    a = p.act(None, info)
    assert a[0] == GraspPolicy.for_object("box", "secr").action_at(1.0)[0]
    np.testing.assert_allclose(a[1:], [-1.0, -0.5], atol=1e-7)
    info["object_pos"] = np.array([0.06, -0.02, 0.4])
    np.testing.assert_allclose(p.act(None, info)[1:], [0.0, -1.0], atol=1e-7)
    for bad in (0.0, -0.01, float("nan")):
        with pytest.raises(ValueError, match="steer_m"):
            ClosedLoopGraspPolicy("secr", steer_m=bad)


@pytest.mark.parametrize(
    "env_id", ["SECR-Grasp-v0", "CCECR-Grasp-v0", "SECRPlanar-Grasp-v0", "CCECRPlanar-Grasp-v0"]
)
def test_every_design_starts_clear_of_the_arm_under_every_draw(env_id):
    """At the randomisation's worst corners (3 mm towards the arm and along y and z, 10 %
    larger) every object of ``GRASP_DESIGNS`` starts clear of the straight arm: a start inside
    it would be pushed out by the full contact stiffness and, held by the clamp, load the arm
    (the earlier CCECR designs started 0-5 mm inside it, up to 11 mm under randomisation)."""
    from secr_env.tasks.grasp import GRASP_DESIGNS, SIZE_RANGE, design_key

    env = gym.make(env_id, randomize=False)
    u = env.unwrapped
    assert u.task.size_range == SIZE_RANGE
    worst = u.task.worst_start_clearance_m(u.model)  # those corners, on a copy of the model
    assert set(worst) == set(GRASP_DESIGNS[design_key(u.params)])
    for obj, clear in worst.items():
        assert clear > 0.0, (obj, clear)
    env.close()


def test_size_range_sets_the_draw_and_refuses_starts_inside_the_arm():
    """``size_range`` is the range of the box's size draw (a one-point range gives exactly that
    size); a range whose largest box could start inside the straight arm, or a malformed one,
    is refused at construction with the parameter named."""
    from secr_env.tasks.grasp import SIZE_RANGE

    env = gym.make("SECR-Grasp-v0", object="box", size_range=(1.05, 1.05))
    u = env.unwrapped
    h = u.objects["box"]
    for seed in (0, 1):
        env.reset(seed=seed)
        np.testing.assert_allclose(u.model.geom_size[h.geom], 1.05 * np.asarray(h.base_size))
    env.close()
    default = gym.make("SECR-Grasp-v0")
    assert default.unwrapped.size_range == SIZE_RANGE
    default.close()
    with pytest.raises(ValueError, match=r"size_range=\[0.9, 1.3\].*box.*inside the arm"):
        gym.make("SECR-Grasp-v0", size_range=(0.9, 1.3))
    for bad in ((1.1, 0.9), (0.0, 1.0), (0.9, float("nan")), (1.0,), "big"):
        with pytest.raises(ValueError, match=r"invalid size_range=.*allowed \(low, high\)"):
            gym.make("SECR-Grasp-v0", size_range=bad)


def test_a_start_inside_the_arm_is_refused():
    """An offset that puts the object into the arm is a clear error naming the options; the
    same environment then resets and steps normally. (The env is reset once first: gymnasium's
    passive checker cannot step an env whose very first reset raised.)"""
    env = gym.make("SECR-Grasp-v0", object="box", randomize=False)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"object_offset_m.*inside the arm"):
        env.reset(seed=0, options={"object_offset_m": [-0.02, 0.0, 0.0]})
    _, info = env.reset(seed=0, options={"object_offset_m": [0.01, 0.0, 0.0]})
    assert info["arm_gap"] > 0.0
    _, _, term, trunc, info = env.step(np.zeros(3, dtype=np.float32))
    assert not (term or trunc) and info["arm_gap"] > 0.0
    env.close()


def test_the_fast_ccecr_model_has_its_own_designs():
    """The fast CCECR model's grasp reads its own rows of ``GRASP_DESIGNS`` (poses and levels),
    every other robot its family's."""
    from secr_env.policies import TunedGraspPolicy
    from secr_env.tasks.grasp import GRASP_DESIGNS, design_key

    fast = gym.make("CCECRPlanar-Grasp-v0")
    assert design_key(fast.unwrapped.params) == "ccecr_planar"
    assert TunedGraspPolicy.for_env(fast).variant == "ccecr_planar"
    want = {o: d.pos_m for o, d in GRASP_DESIGNS["ccecr_planar"].items()}
    assert fast.unwrapped.task.nominal == want
    for env_id, key in (("CCECR-Grasp-v0", "ccecr"), ("SECRPlanar-Grasp-v0", "secr")):
        assert design_key(gym.make(env_id).unwrapped.params) == key
