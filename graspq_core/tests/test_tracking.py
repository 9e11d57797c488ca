import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.errors import InputError
from graspq_core.tracking import TrackingNoise, noisy_pose
from graspq_core.types import Pose


def test_noise_statistics_match_the_configured_std():
    rng = np.random.default_rng(1)
    truth = Pose(np.array([0.6, 0.0, 0.1]), np.array([0.0, 0.0, 0.0, 1.0]), 'world')
    noise = TrackingNoise(position_std=0.004, orientation_std=0.03)
    poses = [noisy_pose(truth, noise, rng) for _ in range(4000)]
    errors = np.array([p.position - truth.position for p in poses])
    angles = np.array([Rotation.from_quat(p.quaternion).as_rotvec() for p in poses])
    assert np.allclose(errors.std(axis=0), 0.004, rtol=0.06)
    assert np.allclose(errors.mean(axis=0), 0.0, atol=0.0005)
    assert np.allclose(angles.std(axis=0), 0.03, rtol=0.06)
    assert all(p.frame_id == 'world' for p in poses[:5])
    assert np.allclose([np.linalg.norm(p.quaternion) for p in poses[:50]], 1.0)


def test_zero_noise_is_identity_and_bad_noise_is_rejected():
    rng = np.random.default_rng(0)
    truth = Pose(np.array([1.0, 2.0, 3.0]), Rotation.from_euler('z', 0.3).as_quat(), 'base_link')
    same = noisy_pose(truth, TrackingNoise(0.0, 0.0), rng)
    assert np.allclose(same.position, truth.position)
    assert np.allclose(same.quaternion, truth.quaternion)
    with pytest.raises(InputError, match='position_std'):
        noisy_pose(truth, TrackingNoise(-1.0, 0.0), rng)


def test_noise_turns_the_orientation_in_the_pose_frame_as_scipy_composes_it():
    rng = np.random.default_rng(4)
    noise = TrackingNoise(0.002, 0.2)
    for seed in range(50):
        truth = Pose(rng.normal(size=3), Rotation.random(random_state=seed).as_quat(), 'world')
        moved = noisy_pose(truth, noise, np.random.default_rng(seed))
        replay = np.random.default_rng(seed)
        offset = replay.normal(0.0, noise.position_std, 3)
        delta = Rotation.from_rotvec(replay.normal(0.0, noise.orientation_std, 3))
        expected = (delta * Rotation.from_quat(truth.quaternion)).as_quat()
        assert np.allclose(moved.position, truth.position + offset)
        assert Rotation.from_quat(moved.quaternion).approx_equal(Rotation.from_quat(expected),
                                                                 atol=1e-9)
