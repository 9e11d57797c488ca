import numpy as np
import pybullet as pb
import pytest

from graspq_core.errors import InputError
from graspq_core.execution.arm import pose_error, settle
from graspq_core.simulation.config import load_config
from graspq_core.execution.handmade import upright_orientation
from graspq_core.simulation.world import gravity_in_object, matrix_pose, pose_matrix


def test_config_defaults_and_overrides():
    cfg = load_config()
    assert cfg.physics.timestep == pytest.approx(1 / 240)
    assert cfg.protocol.lift_height == pytest.approx(0.15)
    assert cfg.protocol.lift_height_large == pytest.approx(0.25)
    assert cfg.protocol.hold_time == pytest.approx(3.0)
    tuned = load_config(overrides={'friction': {'hand_object': 0.9}})
    assert tuned.friction.hand_object == 0.9
    assert tuned.friction.table_object == cfg.friction.table_object


def test_config_rejects_unknown_and_bad_values():
    with pytest.raises(InputError, match='unknown execution setting'):
        load_config(overrides={'friction': {'glue': 1.0}})
    with pytest.raises(InputError, match='friction.hand_object'):
        load_config(overrides={'friction': {'hand_object': -1.0}})


def test_matrix_pose_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        m = pose_matrix(rng.normal(size=3), q)
        position, quaternion = matrix_pose(m)
        assert np.allclose(pose_matrix(position, quaternion), m, atol=1e-9)


def test_gravity_vector_follows_the_stable_pose(scenes):
    scene = scenes('box')
    world, obj = scene.world, scene.obj
    upright = upright_orientation(obj)
    assert np.allclose(gravity_in_object(world.stable_pose(upright)), [0, 0, -1], atol=1e-6)
    vectors = {tuple(np.round(gravity_in_object(world.stable_pose(i)), 3))
               for i in range(len(obj.stable_poses()))}
    assert len(vectors) == 6  # a box rests on each of its six faces


def test_object_rests_on_the_table(scenes):
    scene = scenes('box')
    world = scene.world
    rest = world.stable_pose(0)
    world.set_object_pose(rest)
    settle(world, 0.5)
    moved = pose_error(rest, world.object_pose())
    assert moved[0] < 0.003 and moved[1] < 0.02
    lowest = (scene.obj.mesh.vertices @ world.object_pose()[:3, :3].T
              + world.object_pose()[:3, 3])[:, 2].min()
    assert lowest == pytest.approx(world.table_top, abs=0.003)


def test_hand_is_held_at_the_flange(scenes):
    world = scenes('box').world
    q = np.array(world.cfg.arm.initial_joints) + 0.1
    world.set_arm(q, teleport_hand=True)
    settle(world, 0.2)
    error = pose_error(world.hand_pose(), world.flange_target())
    assert error[0] < 1e-3 and error[1] < 1e-2
    state = pb.getLinkState(world.arm, world.flange, computeForwardKinematics=True,
                            physicsClientId=world.client)
    offset = np.linalg.inv(pose_matrix(state[4], state[5])) @ world.hand_pose()
    cfg = world.cfg.mount
    assert offset[2, 3] == pytest.approx(cfg.flange + cfg.adapter, abs=1e-3)
    assert np.linalg.norm(offset[:2, 3]) < 1e-3
    world.set_arm(world.cfg.arm.initial_joints, teleport_hand=True)


def test_unknown_stable_pose_is_an_input_error(scenes):
    with pytest.raises(InputError, match='stable poses'):
        scenes('box').world.stable_pose(99)


def test_object_spinning_friction_is_the_pair_value(scenes):
    # bullet multiplies the two bodies' spinning coefficients: hand links and table carry 1
    world = scenes('box').world
    for body, link in [(world.hand_body, -1), (world.hand_body, 0), (world.table, -1)]:
        assert pb.getDynamicsInfo(body, link, physicsClientId=world.client)[7] == pytest.approx(1.0)
    spinning = pb.getDynamicsInfo(world.object_body, -1, physicsClientId=world.client)[7]
    assert spinning == pytest.approx(world.cfg.friction.spinning) and spinning > 0
