import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.analysis.perturbation import perturb_pose, pose_distance
from graspq_core.errors import InputError
from graspq_core.types import Pose


def reference():
    return Pose(np.array([0.1, -0.05, 0.2]),
                Rotation.from_euler('xyz', [0.3, -0.8, 1.2]).as_quat(), 'object')


def test_variations_have_thesis_spread_in_the_hand_frame():
    ref = reference()
    poses, distances = perturb_pose(ref, n=4000, seed=0)
    rot = Rotation.from_quat(ref.quaternion)
    local_shift = rot.inv().apply(np.array([p.position for p in poses]) - ref.position)
    assert np.allclose(local_shift.std(axis=0), 0.01, rtol=0.06)
    assert np.allclose(local_shift.mean(axis=0), 0.0, atol=1e-3)
    local_rot = (rot.inv() * Rotation.from_quat([p.quaternion for p in poses])).as_rotvec()
    assert np.allclose(local_rot.std(axis=0), 0.1, rtol=0.06)
    assert all(p.frame_id == 'object' for p in poses)
    assert distances.shape == (4000,)


def test_distances_agree_with_pose_distance():
    ref = reference()
    poses, distances = perturb_pose(ref, n=20, seed=5)
    for pose, d in zip(poses, distances):
        assert pose_distance(ref, pose)[0] == pytest.approx(d, rel=1e-6)


def test_seeded_and_validated():
    a, _ = perturb_pose(reference(), n=3, seed=7)
    b, _ = perturb_pose(reference(), n=3, seed=7)
    assert all(np.allclose(p.position, q.position) for p, q in zip(a, b))
    zero, d = perturb_pose(reference(), n=2, sigma_translation=0.0, sigma_rotation=0.0)
    assert np.allclose(zero[0].position, reference().position) and np.all(d == 0)
    with pytest.raises(InputError):
        perturb_pose(Pose(np.zeros(3), np.array([0, 0, 0, 2.0])), n=3)
    with pytest.raises(InputError):
        perturb_pose(reference(), n=-1)
    dist, trans, angle = pose_distance(Pose.identity(), Pose(np.array([0.03, 0, 0.04]),
                                                             Rotation.from_rotvec(
                                                                 [0, 0, 0.5]).as_quat()))
    assert trans == pytest.approx(0.05) and angle == pytest.approx(0.5)
    assert dist == pytest.approx(np.hypot(0.05, 0.05))
