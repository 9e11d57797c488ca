import numpy as np
import pybullet as pb
import pytest

from graspq_core.execution.handmade import top_down_candidate, upright_orientation
from graspq_core.execution.protocol import REASONS, lift_height, run_try
from graspq_core.execution.sim_robot import SimRobot
from graspq_core.metrics import METRIC_NAMES
from graspq_core.types import PROTOCOL_STEPS


def _try(scene, candidate, orientation, seed, index=0, **kwargs):
    return run_try(scene.world, scene.kin, candidate, orientation, np.random.default_rng(seed),
                   index, **kwargs)


@pytest.fixture(scope='module')
def power(scenes):
    """A wide power grasp on the light box: palm 1 cm above its top, fingers down its sides."""
    scene = scenes('box', 'light')
    orientation = upright_orientation(scene.obj)
    return scene, top_down_candidate(scene.world, orientation, standoff=0.01), orientation


def test_power_grasp_on_a_light_box_succeeds_through_all_ten_steps(power):
    scene, cand, orientation = power
    seen = []
    result = _try(scene, cand, orientation, 0, 3, on_step=lambda step, i: seen.append((step, i)))
    record = result.record
    assert record.score == 'SUCCESS' and record.reason == 'ok' and record.last_step == 'RETURN'
    assert [s for s, _ in seen] == list(PROTOCOL_STEPS[1:11])  # the ten steps, no optional DISTURB
    assert all(i == 3 for _, i in seen)
    assert result.steps == list(PROTOCOL_STEPS[1:11]) and not result.cancelled
    assert record.hold_time == pytest.approx(3.0, abs=0.02)
    assert record.lift_height == pytest.approx(0.15)
    assert np.allclose(record.gravity, [0, 0, -1], atol=0.02)
    # contacts in the object frame, on the box surface
    assert len(record.contacts) >= 3
    lo, hi = scene.obj.bounds
    centre = scene.obj.center
    for c in record.contacts:
        assert np.all(c.point > lo - 0.004) and np.all(c.point < hi + 0.004)
        assert abs(np.linalg.norm(c.normal) - 1) < 1e-6
        assert np.dot(c.normal, c.point - centre) < 0  # normals point into the object
    assert set(record.metrics) == set(METRIC_NAMES)
    assert np.isfinite(record.metrics['QA1'])
    # the estimate differs from the truth by tracking noise of a few millimetres
    offset = np.linalg.norm(record.estimated_object_pose.position
                            - record.true_object_pose.position)
    assert 0 < offset < 0.03
    assert result.sim_time > record.hold_time
    assert result.stream is not None and len(result.stream['hand_poses']) > 10


def test_same_seed_same_try_and_noise_makes_tries_differ(power):
    scene, cand, orientation = power
    a = _try(scene, cand, orientation, 11, record_stream=False).record
    c = _try(scene, cand, orientation, 12, record_stream=False).record
    b = _try(scene, cand, orientation, 11, record_stream=False).record
    # every try starts from the saved resting state: the same seed gives the same try,
    # whatever ran before it
    assert np.allclose(a.estimated_object_pose.position, b.estimated_object_pose.position)
    assert np.allclose(a.hand_pose.position, b.hand_pose.position, atol=1e-9)
    assert len(a.contacts) == len(b.contacts)
    assert np.allclose([x.point for x in a.contacts], [x.point for x in b.contacts], atol=1e-9)
    assert not np.allclose(a.estimated_object_pose.position, c.estimated_object_pose.position)
    assert not np.allclose(a.hand_pose.position, c.hand_pose.position)


def test_fingertip_grasp_on_the_edge_of_a_heavy_toaster_fails(scenes):
    # over one end of the 27 cm toaster, turned so that the fingertips catch its top edge; lifted
    # 15 cm (the default 25 cm of a large object puts a top grasp of it out of the arm's reach)
    scene = scenes('toaster', 'heavy', config={'protocol': {'lift_height_large': 0.15}})
    orientation = upright_orientation(scene.obj)
    cand = top_down_candidate(scene.world, orientation, standoff=0.03, roll=np.pi / 2,
                              offset=(-0.12, 0.0))  # the end nearer the arm
    record = _try(scene, cand, orientation, [5, 0], record_stream=False).record
    assert record.score == 'FAIL'
    assert record.reason in ('slipped_on_lift', 'dropped_on_hold')
    assert record.last_step in ('LIFT', 'HOLD')
    assert record.lift_height == pytest.approx(0.15)  # a large object, as configured
    assert record.contacts


def test_a_fingertip_grasp_that_holds_the_bottle_slips_when_the_bottle_weighs_2_kg(scenes):
    # palm 3 cm above the bottle's cap: only the three fingertips hold the cap. mu N >= m g: the
    # BH8-282 is rated about 2 kg (20 N) at each fingertip, so with mu 0.4 the tips can carry
    # about 0.4 x 3 x 15-20 N = 18-24 N: the 0.18 kg light bottle (1.8 N) is held, at 2 kg
    # (19.6 N) it slips (measured: 0.18 kg 3 of 3 held, 2, 5, 10 and 30 kg 3 of 3 slipped)
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    light = scenes('bottle', 'light')
    heavy_obj = load_object('bottle', mass=2.0)
    heavy_world = World.create(heavy_obj, 'barrett')
    heavy_kin = ArmKinematics(heavy_world.urdf_path, heavy_world.cfg.arm)
    scores = {}
    try:
        for name, (world, kin, obj) in {'light': (light.world, light.kin, light.obj),
                                        '2 kg': (heavy_world, heavy_kin, heavy_obj)}.items():
            orientation = upright_orientation(obj)
            cand = top_down_candidate(world, orientation, standoff=0.03)
            # the lifted pose is at the edge of the arm's reach: noise makes some tries Not valid
            records = [run_try(world, kin, cand, orientation, np.random.default_rng([5, i]), i,
                               record_stream=False).record for i in range(6)]
            records = [r for r in records if r.score in ('SUCCESS', 'FAIL')][:3]
            assert len(records) == 3
            assert all(r.object_mass == pytest.approx(obj.mass) for r in records)
            scores[name] = [(r.score, r.reason) for r in records]
    finally:
        heavy_world.close()
        heavy_kin.close()
    assert scores['light'] == [('SUCCESS', 'ok')] * 3, scores
    assert all(score == 'FAIL' and reason in ('slipped_on_lift', 'dropped_on_hold')
               for score, reason in scores['2 kg']), scores


def test_unreachable_object_is_not_valid_with_ik_failed(scenes):
    far = {'table': {'center_xy': [1.9, 0.0]}, 'object': {'xy': [1.9, 0.0]}}
    scene = scenes('box', 'light', config=far)
    orientation = upright_orientation(scene.obj)
    cand = top_down_candidate(scene.world, orientation)
    seen = []
    result = _try(scene, cand, orientation, 0, on_step=lambda s, i: seen.append(s))
    assert result.record.score == 'UNKNOWN'
    assert result.record.reason == 'ik_failed'
    assert result.record.last_step == 'CHECK_FEASIBLE'
    assert seen == ['INITIAL_POSE', 'ESTIMATE_POSE', 'CHECK_FEASIBLE']


def test_grasp_through_the_table_is_a_table_collision(power):
    scene, _, orientation = power
    cand = top_down_candidate(scene.world, orientation, standoff=-0.2)
    result = _try(scene, cand, orientation, 0, record_stream=False)
    assert (result.record.score, result.record.reason) == ('UNKNOWN', 'table_collision')


def test_hand_driven_into_the_object_is_a_collision_on_approach(power):
    scene, _, orientation = power
    cand = top_down_candidate(scene.world, orientation, standoff=-0.03)
    seen = []
    result = _try(scene, cand, orientation, 0, on_step=lambda s, i: seen.append(s),
                  record_stream=False)
    assert (result.record.score, result.record.reason) == ('UNKNOWN', 'collision_on_approach')
    assert result.record.last_step == 'APPROACH' and seen[-1] == 'APPROACH'


def test_closing_far_above_the_object_touches_nothing_and_fails(power):
    scene, _, orientation = power
    # 15 cm above the box: beyond the reach of the fingertips (12 cm from the palm)
    cand = top_down_candidate(scene.world, orientation, standoff=0.15)
    result = _try(scene, cand, orientation, 0, record_stream=False)
    record = result.record
    assert (record.score, record.reason, record.last_step) == ('FAIL', 'no_contact_on_close',
                                                               'CLOSE')
    assert record.contacts == [] and all(np.isnan(v) for v in record.metrics.values())
    assert result.steps[-2:] == ['CLOSE', 'OPEN']


def test_cancel_during_the_lift_releases_the_object_then_stops(power):
    scene, cand, orientation = power
    world = scene.world
    seen = []
    result = _try(scene, cand, orientation, 1, on_step=lambda s, i: seen.append(s),
                  cancel=lambda: 'LIFT' in seen)
    assert result.cancelled
    assert seen[-3:] == ['LIFT', 'PLACE', 'OPEN'] and 'RETURN' not in seen
    assert (result.record.score, result.record.reason) == ('UNKNOWN', 'cancelled')
    # released: the fingers are open and the object is back on the table
    q_open = world.mhand.configuration(cand.preshape)
    assert np.allclose(world.mhand.positions(), q_open, atol=0.1)
    lowest = (scene.obj.mesh.vertices @ world.object_pose()[:3, :3].T
              + world.object_pose()[:3, 3])[:, 2].min()
    assert lowest < world.table_top + 0.01
    # placed, not dropped: the hand came down to the grasp pose + 2 cm before opening
    placed = result.stream['hand_poses'][-1][1].position[2]
    grasped = result.record.hand_pose.position[2]
    assert placed == pytest.approx(grasped + 0.02, abs=0.01)


def test_reason_codes_are_documented_with_their_score():
    for score, meaning in REASONS.values():
        assert score in ('SUCCESS', 'FAIL', 'UNKNOWN') and meaning
    for code in ('ok', 'ik_failed', 'table_collision', 'collision_on_approach',
                 'object_moved_before_close', 'no_contact_on_close', 'slipped_on_lift',
                 'dropped_on_hold', 'robot_timeout', 'motion_refused', 'trajectory_rejected',
                 'trajectory_aborted', 'trajectory_cancelled', 'goal_tolerance_violated',
                 'path_tolerance_violated'):
        assert code in REASONS


def test_large_objects_are_lifted_25_cm(scenes):
    scene = scenes('box')
    assert lift_height(scene.obj, scene.world.cfg) == pytest.approx(0.15)
    from graspq_core.objects import load_object
    toaster = load_object('toaster')
    assert toaster.size_class == 'large'
    assert lift_height(toaster, scene.world.cfg) == pytest.approx(0.25)


def test_stalled_fingers_keep_squeezing(power):
    from graspq_core.closure import ClosureSettings, close_hand
    from graspq_core.closure import keep_squeezing
    scene, cand, orientation = power
    world, mh = scene.world, scene.world.mhand
    world.restore_rest(orientation)
    q_open = mh.configuration(cand.preshape)
    mh.reset(q_open)
    grasp = world.resting_pose(orientation) @ cand.pose.matrix()
    q = scene.kin.solve(grasp)[0]
    world.set_arm(q, teleport_hand=True)
    steps, info = close_hand(mh, q_open, ClosureSettings(dt=world.dt, max_time=2.0))
    assert info['driving'].dtype == bool and info['driving'].any()
    keep_squeezing(mh, info)
    world.step(60)
    # each driven distal joint still pushes at (about) its stall torque a quarter second later
    states = pb.getJointStates(world.hand_body, mh.joint_ids.tolist(), physicsClientId=world.client)
    torques = np.abs([s[3] for s in states])
    pushing = info['driving'] & (info['targets'] > mh.positions() + 0.5 * mh.lag_tol)
    assert pushing.any()
    assert np.all(torques[pushing] > 0.8 * info['forces'][pushing])


class _FaultyRobot:
    """The simulated robot whose feedback stops at the first straight-line motion after ``after``
    (a real robot's driver dying mid-try)."""

    def __new__(cls, scene, after):
        from graspq_core.execution.robot import RobotFault

        class Faulty(SimRobot):
            halted = 0
            lines = 0

            def move_line(self, *args, **kwargs):
                self.lines += 1
                if self.lines > after:
                    raise RobotFault('robot_timeout', 'no joint states for 0.5 s')
                return super().move_line(*args, **kwargs)

            def halt(self):
                self.halted += 1
                self.world.mhand.reset(self.world.mhand.lower)

        return Faulty(scene.world, scene.kin)


@pytest.mark.parametrize('after, step', [(0, 'APPROACH'), (1, 'LIFT')])
def test_a_robot_fault_ends_the_try_not_valid_after_a_halt(power, after, step):
    from graspq_core.execution.protocol import run_protocol
    scene, cand, orientation = power
    robot = _FaultyRobot(scene, after)
    result = run_protocol(robot, cand, orientation, np.random.default_rng(0))
    record = result.record
    assert (record.score, record.reason, record.last_step) == ('UNKNOWN', 'robot_timeout', step)
    assert robot.halted == 1 and result.steps[-1] == step and 'no joint states' in result.fault
    # the next try on the same scene runs through
    again = run_protocol(SimRobot(scene.world, scene.kin), cand, orientation,
                         np.random.default_rng(0))
    assert again.record.score == 'SUCCESS'


@pytest.mark.parametrize('said, expected', [(None, ('SUCCESS', 'ok', 'RETURN')),
                                            ('SUCCESS', ('SUCCESS', 'ok', 'RETURN')),
                                            ('FAIL', ('FAIL', 'operator_fail', 'HOLD')),
                                            ('UNKNOWN', ('UNKNOWN', 'operator_not_valid', 'HOLD'))])
def test_the_operators_verdict_overrules_the_judged_hold(power, said, expected):
    scene, cand, orientation = power
    asked = []

    def verdict(record):
        asked.append(record.score)
        return said

    result = _try(scene, cand, orientation, 0, record_stream=False, verdict=verdict)
    record = result.record
    assert (record.score, record.reason, record.last_step) == expected
    assert asked == ['SUCCESS']            # asked once, with the judgement so far
    if said in ('FAIL', 'UNKNOWN'):        # let go where it is: no place, no return
        assert result.steps[-2:] == ['HOLD', 'OPEN']


def test_no_verdict_is_asked_before_the_lift(power):
    scene, _, orientation = power
    cand = top_down_candidate(scene.world, orientation, standoff=0.15)
    asked = []
    record = _try(scene, cand, orientation, 0, record_stream=False,
                  verdict=lambda r: asked.append(r) or 'SUCCESS').record
    assert record.reason == 'no_contact_on_close' and not asked
