"""The rank-grasps pipeline the nodes call: generate -> close -> predict -> rank."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.errors import InputError
from graspq_core.learning import GraspSuccessPredictor
from graspq_core.learning.synthetic import synthetic_campaign
from graspq_core.ranking import GraspPipeline
from graspq_core.types import Pose


@pytest.fixture(scope='module')
def predictor():
    table = synthetic_campaign(n_objects=4, candidates_per_object=6, seed=2)
    return GraspSuccessPredictor(classifier='logreg', grid='none', n_splits=3).fit(table)


@pytest.fixture(scope='module')
def pipeline():
    return GraspPipeline()


def test_rank_is_sorted_and_limited(pipeline, predictor):
    ranked, n_cand, n_eval = pipeline.rank('box', 'barrett', predictor, max_grasps=4,
                                           max_candidates=24, seed=1)
    assert n_cand == 24 and 0 < n_eval <= n_cand
    assert 1 <= len(ranked) <= 4
    assert [r.rank for r in ranked] == list(range(1, len(ranked) + 1))
    p = [r.prediction['success_probability'] for r in ranked]
    assert p == sorted(p, reverse=True)
    assert all(r.closure.status == 'ok' for r in ranked)
    again, _, _ = pipeline.rank('box', 'barrett', predictor, max_grasps=4, max_candidates=24,
                                seed=1)
    assert [r.candidate.id for r in again] == [r.candidate.id for r in ranked]  # deterministic


def test_min_probability_filters(pipeline, predictor):
    ranked, _, _ = pipeline.rank('box', 'barrett', predictor, max_grasps=50,
                                 min_success_probability=1.0, max_candidates=12, seed=1)
    assert all(r.prediction['success_probability'] >= 1.0 for r in ranked)
    with pytest.raises(InputError, match='max_grasps'):
        pipeline.rank('box', 'barrett', predictor, max_grasps=0)
    with pytest.raises(InputError, match='min_success_probability'):
        pipeline.rank('box', 'barrett', predictor, max_grasps=1, min_success_probability=2.0)


def test_support_filter_drops_hands_below_the_table():
    # the thesis sampler's hands come from every side (the table sampler's never go below)
    from graspq_core.candidates import CandidateParams
    pipeline = GraspPipeline(CandidateParams(sampler='thesis'))
    upright = Pose(np.array([0.5, 0.0, 0.3]), np.array([0.0, 0.0, 0.0, 1.0]), 'world')
    all_candidates, none_dropped = pipeline.generate_counted('box', 'barrett', 40, 3)
    kept, dropped = pipeline.generate_counted('box', 'barrett', 40, 3, object_pose=upright)
    assert none_dropped == 0 and dropped > 0 and len(kept) + dropped == len(all_candidates)
    # a kept hand approaching from below the table's plane would be a bug
    for c in kept:
        pose = upright.compose(c.pose)
        assert pose.position[2] > 0.3
    # with the object's resting pose known, only approaches from above or level are generated
    rest = pipeline.object('box').stable_poses()[pipeline.resting_pose_of('box', upright)][0]
    assert all((rest[:3, :3] @ c.approach['direction'])[2] <= 0.2 + 1e-9 for c in kept)
    assert any((rest[:3, :3] @ c.approach['direction'])[2] > 0.2 for c in all_candidates)
    # turning the object upside down changes which side is free
    flipped = Pose(upright.position, Rotation.from_euler('x', np.pi).as_quat(), 'world')
    kept_flipped, _ = pipeline.generate_counted('box', 'barrett', 40, 3, object_pose=flipped)
    assert {c.id for c in kept_flipped} != {c.id for c in kept}


def test_unknown_names_are_input_errors(pipeline):
    with pytest.raises(InputError):
        pipeline.generate('no_such_object', 'barrett', 5)
    with pytest.raises(InputError):
        pipeline.generate('box', 'no_such_hand', 5)


def test_reachable_only_keeps_grasps_the_executor_can_start(pipeline, predictor):
    from graspq_core.execution.feasibility import feasible
    with pipeline.reachability('bottle', 'barrett') as checker:
        pose = Pose.from_matrix(checker.world.resting_pose(0), 'world')
    full = pipeline.rank_detailed('bottle', 'barrett', predictor, 100, max_candidates=80, seed=4,
                                  object_pose=pose)
    loose = pipeline.rank_detailed('bottle', 'barrett', predictor, 100, max_candidates=80, seed=4,
                                   object_pose=pose, reachable_only=False)
    unreachable = sum(full.dropped.get(k, 0) for k in ('ik_failed', 'table_collision'))
    # reachability is checked before the closing too: what the arm cannot start is not closed
    assert unreachable > 0 and full.n_evaluated < loose.n_evaluated
    assert {g.candidate.id for g in full.ranked} <= {g.candidate.id for g in loose.ranked}
    assert sum(v for k, v in full.dropped.items() if k != 'below_support') \
        + full.n_evaluated == full.n_candidates
    for g in full.ranked:
        # the joints it carries reach the grasp, and step 3's check agrees at this pose
        assert g.reach.reason == 'ok' and g.reach.q_grasp.shape == (7,)
        with pipeline.reachability('bottle', 'barrett') as checker:
            assert feasible(checker.world, checker.kin, g.reach.grasp, g.candidate.preshape,
                            lift=checker.lift)[0] == 'ok'
        # what is checked and executed is the pose the closure closed from (the approach stops
        # at the first touch of any link, often centimetres before the generator's pose)
        assert np.allclose(g.candidate.pose.matrix(), g.closure.grasp.hand_pose.matrix())
        assert np.allclose(g.reach.grasp, pose.matrix() @ g.closure.grasp.hand_pose.matrix())
    # the model sees where gravity points in the object frame and the object's mass
    from graspq_core.simulation.world import gravity_in_object
    assert np.allclose([full.context[f'gravity_{a}'] for a in 'xyz'],
                       gravity_in_object(pose.matrix()))
    assert full.context['object_mass'] == pytest.approx(pipeline.object('bottle').mass)
    with pytest.raises(InputError, match='mass'):
        pipeline.rank_detailed('bottle', 'barrett', predictor, 1, object_pose=pose, object_mass=-1)
