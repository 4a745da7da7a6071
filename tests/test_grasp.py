"""Grasp environment and scripted policies."""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import secr_env  # noqa: F401
from secr_env.policies import (
    ContractBendPolicy,
    CurlPolicy,
    GraspPolicy,
    TunedGraspPolicy,
    UncurlPolicy,
    run_episode,
)
from secr_env.tasks.grasp import MASS_RANGE, OBJECTS, add_contact_sensors


def _episode(env, policy, seed):
    return run_episode(env, policy, seed=seed).info


@pytest.mark.parametrize("obj", OBJECTS)
def test_scripted_grasp_holds_every_object(obj):
    # Two fixed seeds, each object; held-out rates over 100 seeds: docs/grasp-physics.md.
    env = gym.make("SECR-Grasp-v0", object=obj)
    for seed in (2, 3):
        info = _episode(env, GraspPolicy.for_object(obj), seed)
        assert info["is_success"], (obj, seed, info["object_drop"])
        assert info["released"] and info["object_displacement"] < 0.03
        assert info["time"] == pytest.approx(5.0)


def test_an_object_thrown_upwards_is_not_held():
    """Held means staying within 30 mm of the release point, not merely not falling: an object
    flung upwards at release (what an early PPO policy learned to do) is lost."""
    env = gym.make("SECR-Grasp-v0", object="box")
    env.reset(seed=2)
    u = env.unwrapped
    script = GraspPolicy.for_object("box")
    info: dict = {}
    while not info.get("released"):
        _, _, term, trunc, info = env.step(script.action_at(u.data.time))
    h = u.objects[u.active]
    u.data.qvel[h.qvel : h.qvel + 3] = [0.0, 0.0, 5.0]  # m/s, upwards
    for _ in range(10):
        _, reward, term, trunc, info = env.step(script.action_at(u.data.time))
        if term:
            break
    assert term and not info["is_success"]
    assert info["object_drop"] == 0.0 and info["object_displacement"] >= 0.03


def test_without_grasp_the_object_falls():
    env = gym.make("SECR-Grasp-v0", object="cylinder")
    env.reset(seed=0)
    done, info, t_end = False, {}, 0.0
    rest = np.full(3, -1.0, np.float32)
    while not done:
        _, _, term, trunc, info = env.step(rest)
        done = term or trunc
        t_end = info["time"]
    assert term and not info["is_success"]
    assert 3.0 < t_end < 5.0  # lost soon after the support is taken away (at 3 s)


@pytest.mark.parametrize("obj", OBJECTS)
def test_parked_objects_ride_massless_and_touch_nothing(obj):
    """The objects not in use ride 2 m above the active one (in the free body's frame), with no
    mass, touching nothing, through a whole scripted grasp of ``obj`` (they keep their
    collision filters). The scene has one free body for all four objects: nv is the robot's
    plus 6 (was plus 24 with a free body per object)."""
    env = gym.make("SECR-Grasp-v0", object=obj)
    u = env.unwrapped
    env.reset(seed=0)
    bend = gym.make("SECR-Bend-v0").unwrapped  # the robot alone
    assert u.model.nv == bend.model.nv + 6
    assert int(np.sum(u.model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)) == 1
    active = u.objects[obj]
    parked = [h for name, h in u.objects.items() if name != obj]
    parked_geoms = {h.geom for h in parked}
    assert u.model.body_mass[active.body] > 0
    np.testing.assert_array_equal(u.model.body_pos[active.body], 0.0)
    pol = GraspPolicy.for_object(obj, "secr")
    for _ in range(250):
        env.step(pol.action_at(u.data.time))
        touching = {int(g) for c in u.data.contact[: u.data.ncon] for g in c.geom}
        assert not touching & parked_geoms
        for h in parked:
            assert u.model.body_mass[h.body] == 0.0
            # 2 m above the active object, along the free body's z axis
            offset = u.data.xpos[h.body] - u.data.xpos[active.body]
            assert np.linalg.norm(offset) == pytest.approx(2.0, abs=1e-9)
            assert u.data.xpos[h.body][2] > 1.0


def test_a_parked_object_that_touches_anything_ends_the_hold():
    """A parked object can touch something only if the active one tumbled (it rides on it):
    such a contact counts as the object touching something other than the robot (lost),
    in the single env's contact lists and in the batched env's contact sensors alike."""
    for contact_sensors in (False, True):
        hook = add_contact_sensors if contact_sensors else None
        env = gym.make("SECR-Grasp-v0", object="box", scene_hook=hook)
        u = env.unwrapped
        env.reset(seed=0)
        rest = np.full(3, -1.0, np.float32)
        _, _, term, _, info = env.step(rest)
        assert not term and not info["is_success"]
        # Turn the free body upside down on its start pose: the parked objects go 2 m below it,
        # through the floor.
        q = u.objects["box"].qpos
        u.data.qpos[q + 3 : q + 7] = (0.0, 1.0, 0.0, 0.0)
        mujoco.mj_forward(u.model, u.data)
        parked = {h.geom for n, h in u.objects.items() if n != "box"}
        touching = {int(g) for c in u.data.contact[: u.data.ncon] for g in c.geom}
        assert touching & parked
        state = u._state()
        if contact_sensors:
            state.sensordata = u.data.sensordata[None].copy()
        m = u.task._measure(np.zeros(1, dtype=int), state)
        assert bool(m["other"][0])


def test_random_object_and_randomisation_ranges():
    env = gym.make("SECR-Grasp-v0")
    u = env.unwrapped
    seen, masses = set(), []
    for seed in range(12):
        _, info = env.reset(seed=seed)
        seen.add(info["object"])
        h = u.objects[info["object"]]
        masses.append(u.model.body_mass[h.body] / h.base_mass)
        # The support holds the active object at the start, and only it.
        for name, other in u.objects.items():
            assert u.data.eq_active[other.weld] == int(name == info["object"])
    assert seen == set(OBJECTS)
    assert MASS_RANGE[0] <= min(masses) and max(masses) <= MASS_RANGE[1]
    assert np.ptp(masses) > 0.1


def test_invalid_grasp_arguments_raise():
    with pytest.raises(ValueError, match="object"):
        gym.make("SECR-Grasp-v0", object="banana")
    with pytest.raises(ValueError, match="grasp_time_s"):
        gym.make("SECR-Grasp-v0", grasp_time_s=0.0)
    with pytest.raises(ValueError, match="variant"):
        GraspPolicy.for_object("box", "octopus")


def test_grasp_pickle_round_trip_after_release():
    import pickle

    e = gym.make("SECR-Grasp-v0", object="duster").unwrapped
    e.reset(seed=4)
    pol = GraspPolicy.for_object("duster")
    for _ in range(160):  # past the release at 3 s
        e.step(pol.action_at(e.data.time))
    assert e.released
    clone = pickle.loads(pickle.dumps(e))
    for _ in range(20):
        a = pol.action_at(e.data.time)
        o1, r1, *_ = e.step(a)
        o2, r2, *_ = clone.step(a)
        assert o1.tobytes() == o2.tobytes() and r1 == r2


@pytest.mark.parametrize("variant", ["SECR", "CCECR"])
def test_curl_uncurl_and_contract_bend_policies(variant):
    min_curl = 360.0 if variant == "SECR" else 180.0
    env = gym.make(f"{variant}-Bend-v0", max_episode_steps=150)
    _episode(env, CurlPolicy(), 0)
    u = env.unwrapped
    assert np.degrees(u.idx.rolling_angles(u.data)[:, -1].sum()) >= min_curl
    # Material law: the tip closes before the base.
    env.reset(seed=0)
    theta_mid = None
    for _ in range(40):  # 0.8 s into a 2 s ramp
        env.step(CurlPolicy().action_at(u.data.time))
    theta_mid = u.idx.rolling_angles(u.data)[:, -1]
    assert theta_mid[-1] > 2 * theta_mid[0]

    env = gym.make(f"{variant}-Bend-v0", max_episode_steps=200)
    _episode(env, UncurlPolicy(), 0)
    u = env.unwrapped
    assert np.degrees(np.abs(u.idx.rolling_angles(u.data)).sum()) < 10.0

    env = gym.make(f"{variant}-Contract-v0", max_episode_steps=200)
    info = _episode(env, ContractBendPolicy(), 0)
    u = env.unwrapped
    p = u.params
    assert p.length_m() - info["length"] > 0.5 * sum(
        p.max_contraction_m()[: p.contraction_end_disk()]
    )
    assert np.degrees(u.idx.rolling_angles(u.data)[:, -1].sum()) > 90.0


def test_object_observation_ignores_the_robot():
    """``observation="object"``: 12 values that no robot motion changes before release."""
    from gymnasium.utils.env_checker import check_env

    envs = [gym.make("SECR-Grasp-v0", observation="object") for _ in range(2)]
    check_env(envs[0].unwrapped, skip_render_check=True)
    o0, _ = envs[0].reset(seed=4)
    o1, _ = envs[1].reset(seed=4)
    assert o0.shape == (12,) and envs[0].observation_space.contains(o0)
    np.testing.assert_array_equal(o0, o1)
    for _ in range(40):  # curl one, keep the other straight
        a = envs[0].step(np.array([0.5, -1, -1], np.float32))[0]
        b = envs[1].step(np.array([-1, -1, -1], np.float32))[0]
        np.testing.assert_array_equal(a, b)
    assert a[-1] == pytest.approx(40 * 0.02 / 5.0, abs=1e-6)  # fraction of the episode
    full = gym.make("SECR-Grasp-v0")
    assert full.observation_space.shape[0] > 12
    with pytest.raises(ValueError, match="observation"):
        gym.make("SECR-Grasp-v0", observation="pixels")


def test_the_scripted_grasp_squeezes_after_the_release():
    """The design table's squeeze starts at the environment's release time and is ramped in
    over ``squeeze_s``; the cylinder has none (a squeezed round object is pushed out)."""
    from secr_env.tasks.grasp import GRASP_DESIGNS

    design = GRASP_DESIGNS["secr"]["mouse"]
    assert design.hold_squeeze > 0.0 and GRASP_DESIGNS["secr"]["cylinder"].hold_squeeze == 0.0
    pol = GraspPolicy.for_object("mouse", "secr", release_s=2.5)
    level = np.float32(design.bend_level)
    for t in (2.0, 2.4, 2.5):  # the wrap's level until the release
        assert pol.action_at(t)[0] == level
    mid = pol.action_at(2.5 + pol.squeeze_s / 2)[0]
    assert mid == np.float32(design.bend_level + design.hold_squeeze / 2)
    assert pol.action_at(4.0)[0] == np.float32(design.bend_level + design.hold_squeeze)
    cyl = GraspPolicy.for_object("cylinder", "secr")
    assert cyl.action_at(4.0)[0] == cyl.action_at(2.5)[0]
    # The tuned policies take the release time from the environment.
    env = gym.make("SECR-Grasp-v0", grasp_time_s=2.5, hold_time_s=1.0)
    tuned = TunedGraspPolicy.for_env(env)
    assert tuned.release_s == 2.5
    np.testing.assert_array_equal(
        tuned.act(None, {"time": 2.75, "object": "mouse"}), pol.action_at(2.75)
    )
    for bad in ({"squeeze": -0.1}, {"squeeze_s": -1.0}, {"release_s": float("nan")}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            GraspPolicy(**bad)
    with pytest.raises(ValueError, match="release_s"):
        TunedGraspPolicy("secr", release_s=-1.0)


def test_a_task_batched_after_resets_keeps_the_compiled_object_handles():
    """Resets edit the model (the active object's size, mass and place in the free body): a
    task made from it later (the batched vector env's) must keep the compiled sizes, masses
    and parking places, not read the edited ones."""
    env = gym.make("SECR-Grasp-v0")
    u = env.unwrapped
    fresh = {n: (h.base_mass, h.base_size.copy(), h.park_pos.copy()) for n, h in u.objects.items()}
    for seed in range(6):
        env.reset(seed=seed)
    later = u.task.batched(3)
    for name, (mass, size, park) in fresh.items():
        h = later.objects[name]
        assert h.base_mass == mass > 0
        np.testing.assert_array_equal(h.base_size, size)
        np.testing.assert_array_equal(h.park_pos, park)
        assert np.linalg.norm(park) == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("env_id", "law"),
    [
        ("SECR-Grasp-v0", "uniform"),
        ("CCECR-Grasp-v0", "material"),
        ("SECRPlanar-Grasp-v0", "uniform"),
        ("CCECRPlanar-Grasp-v0", "material"),
    ],
)
def test_grasp_default_stiffness_law_is_the_printed_robots_where_it_is_the_same(env_id, law):
    """The CCECR grasps with the printed robot's law: its disks are equal, so the material
    law's joint stiffness is the uniform law's, bit for bit, and so is a trajectory. A tapered
    robot keeps the uniform law (docs/grasp-physics.md); a law the user names is kept."""
    env = gym.make(env_id)
    assert env.unwrapped.params.stiffness_law == law
    assert gym.make(env_id, robot={"stiffness_law": "material"}).unwrapped.params.stiffness_law == (
        "material"
    )
    if law != "material":
        return
    other = gym.make(env_id, robot={"stiffness_law": "uniform"})
    np.testing.assert_array_equal(
        env.unwrapped.model.jnt_stiffness, other.unwrapped.model.jnt_stiffness
    )
    rng = np.random.default_rng(7)
    for e in (env, other):
        e.reset(seed=5)
    for _ in range(25):
        a = rng.uniform(-1.0, 1.0, 3).astype(np.float32)
        o1, r1, *_ = env.step(a)
        o2, r2, *_ = other.step(a)
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_contact_wrap_backs_off_a_push_and_repulls_after_the_release():
    """With ``push_limit_n`` the closed wrap's command falls at ``rate_per_s`` while the contact
    force is above the limit (and only before the release); ``repull`` is ramped in after the
    release. Without them the command stays at the closing level (the policy's default)."""
    from secr_env.policies import ContactWrapPolicy

    def info(t, wrapped, force, released):
        return {
            "time": t,
            "wrap_angle": 1.2 if wrapped else 0.0,
            "contacts": 2 if wrapped else 0,
            "object_pos": np.zeros(3),
            "contact_force": force,
            "released": released,
        }

    dt = 0.02
    # 0-0.5 s rising, 0.5 s closes, 0.52-0.6 s pushing (2 N), 0.62-1.0 s light (0.5 N), then
    # released at 1.0 s with the push still on: no back-off after the release.
    script = [
        (round(i * dt, 10), i >= 25, 2.0 if 26 <= i <= 30 or i >= 50 else 0.5, i >= 50)
        for i in range(90)
    ]
    plain = ContactWrapPolicy()
    pushy = ContactWrapPolicy(push_limit_n=1.0, repull=0.2, repull_s=0.5)
    bends = {"plain": [], "pushy": []}
    for t, wrapped, force, released in script:
        bends["plain"].append(float(plain.act(None, info(t, wrapped, force, released))[0]))
        bends["pushy"].append(float(pushy.act(None, info(t, wrapped, force, released))[0]))
    closing = -1.0 + 0.8 * 0.5
    assert plain.closed_at == pytest.approx((0.5, closing))
    np.testing.assert_allclose(bends["plain"][25:], closing, atol=1e-6)
    backoff = 0.8 * dt * 5  # five pushing steps at rate_per_s
    np.testing.assert_allclose(bends["pushy"][31:50], closing - backoff, atol=1e-6)
    # repull: half of it 0.25 s after the release, all of it from 0.5 s on
    assert bends["pushy"][50 + 12] == pytest.approx(closing - backoff + 0.2 * 0.48, abs=1e-6)
    np.testing.assert_allclose(bends["pushy"][75:], closing - backoff + 0.2, atol=1e-6)
