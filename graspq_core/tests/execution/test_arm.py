import numpy as np
from scipy.spatial.transform import Rotation

from graspq_core.execution.arm import noisy_matrix, pose_error, rotvec


def _down(x, y, z, roll=0.0):
    pose = np.eye(4)
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0]) @ Rotation.from_euler('z', roll).as_matrix()
    pose[:3, 3] = [x, y, z]
    return pose


def test_ik_reaches_poses_above_the_table_within_tolerance(scenes):
    kin = scenes('box').kin
    for roll in (0.0, 1.2, -2.0):
        target = _down(0.5, 0.1, 0.55, roll)
        q, ok, error = kin.solve(target)
        assert ok
        assert pose_error(kin.fk(q), target)[0] < kin.cfg.ik_position_tolerance
        assert np.all(q >= kin.arm_lower - 1e-9) and np.all(q <= kin.arm_upper + 1e-9)


def test_ik_fails_out_of_reach(scenes):
    kin = scenes('box').kin
    q, ok, error = kin.solve(_down(1.8, 0.0, 0.4))
    assert not ok
    assert error[0] > 0.5


def test_line_waypoints_follow_the_line(scenes):
    kin = scenes('box').kin
    start, goal = _down(0.5, 0.0, 0.6), _down(0.5, 0.0, 0.45)
    q0, ok, _ = kin.solve(start)
    waypoints, ok = kin.line(start, goal, q0, 0.01)
    assert ok and len(waypoints) >= 16
    for q in waypoints[1:]:
        p = kin.fk(q)[:3, 3]
        assert abs(p[0] - 0.5) < 2e-3 and abs(p[1]) < 2e-3


def test_positioning_noise_has_the_configured_spread():
    rng = np.random.default_rng(0)
    base = _down(0.5, 0.0, 0.5)
    samples = np.array([noisy_matrix(base, 0.002, 0.01, rng)[:3, 3] for _ in range(2000)])
    assert np.allclose(samples.std(axis=0), 0.002, rtol=0.1)
    assert np.allclose(samples.mean(axis=0), base[:3, 3], atol=2e-4)


def test_rotvec_matches_scipy():
    for r in Rotation.random(100, random_state=2):
        assert np.allclose(rotvec(r.as_matrix()), r.as_rotvec(), atol=1e-6)
    assert np.allclose(rotvec(np.eye(3)), 0.0)
    half = Rotation.from_rotvec([0, np.pi, 0]).as_matrix()
    assert abs(np.linalg.norm(rotvec(half)) - np.pi) < 1e-6
