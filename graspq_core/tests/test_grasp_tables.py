"""Grasp tables: keys, invalidation, and rankings from a stored table equal to a cold call."""

import shutil

import numpy as np
import pytest

from graspq_core import grasp_tables
from graspq_core.candidates import CandidateParams
from graspq_core.hands import load_hand
from graspq_core.learning import GraspSuccessPredictor
from graspq_core.learning.synthetic import synthetic_campaign
from graspq_core.objects import load_object, make_object
from graspq_core.ranking import GraspPipeline
from graspq_core.types import Pose


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv('GRASPQ_CACHE', str(tmp_path / 'cache'))
    grasp_tables.forget_tables()
    yield
    grasp_tables.forget_tables()


@pytest.fixture(scope='module')
def predictor():
    table = synthetic_campaign(n_objects=4, candidates_per_object=6, seed=2)
    return GraspSuccessPredictor(classifier='logreg', grid='none', n_splits=3).fit(table)


def test_key_changes_with_mesh_hand_and_settings(tmp_path):
    box, hand, params = load_object('box'), load_hand('barrett'), CandidateParams(max_candidates=8)
    key = grasp_tables.table_key(box, hand, params, 0)
    # the object is free while the hand closes: its mass is part of the key
    assert grasp_tables.table_key(load_object('box', variant='heavy'), hand, params, 0) != key
    assert grasp_tables.table_key(box, hand, params, 1) != key
    assert grasp_tables.table_key(box, hand, CandidateParams(max_candidates=9), 0) != key
    moved = box.mesh.copy()
    moved.vertices[0] += 1e-4
    assert grasp_tables.table_key(make_object(moved, mass=0.1, id='box'), hand, params, 0) != key
    # a hand whose description changes is another hand
    folder = tmp_path / 'barrett'
    shutil.copytree(hand.urdf_path.parent, folder)
    assert grasp_tables.table_key(box, load_hand(folder), params, 0) == key
    with open(folder / 'hand.yaml', 'a') as f:
        f.write('\n# retuned\n')
    assert grasp_tables.table_key(box, load_hand(folder), params, 0) != key


def test_table_round_trips_through_its_file():
    box, hand = load_object('box'), load_hand('barrett')
    params = CandidateParams(max_candidates=10)
    built = grasp_tables.build(box, hand, params, seed=2, jobs=1)
    assert built['closed'] == 10 and built['candidates'] == 10
    table = grasp_tables.load_table(box, hand, params, 2)
    grasp_tables.forget_tables()
    read = grasp_tables.load_table(box, hand, params, 2)
    assert read is not table and not read.missing(read.candidates)
    for c in table.candidates:
        a, b = table.results[(c.id, 0)], read.results[(c.id, 0)]
        assert a.status == b.status and a.steps == b.steps
        if a.grasp is None:
            assert b.grasp is None
            continue
        assert np.allclose(a.grasp.joint_positions, b.grasp.joint_positions)
        assert [x.link for x in a.grasp.contacts] == [x.link for x in b.grasp.contacts]
        assert np.allclose([x.point for x in a.grasp.contacts], [x.point for x in b.grasp.contacts])
        if a.metrics is not None:
            assert np.array_equal(a.metrics.values, b.metrics.values, equal_nan=True)
            assert a.metrics.force_closure == b.metrics.force_closure
    rebuilt = grasp_tables.build(box, hand, params, seed=2, jobs=1)
    assert rebuilt['closed'] == 0 and rebuilt['key'] == built['key']


def test_ranking_from_a_stored_table_equals_the_cold_call(predictor, monkeypatch):
    pipeline = GraspPipeline(jobs=1)
    with pipeline.reachability('box', 'barrett') as checker:
        pose = Pose.from_matrix(checker.world.resting_pose(0), 'world')
    cold = pipeline.rank_detailed('box', 'barrett', predictor, 5, max_candidates=20, seed=3,
                                  object_pose=pose)
    grasp_tables.forget_tables()                        # the next call reads the file

    def no_closing(*args, **kwargs):
        raise AssertionError('a stored table must not close again')
    monkeypatch.setattr(grasp_tables, 'close_many', no_closing)
    warm = GraspPipeline(jobs=1).rank_detailed('box', 'barrett', predictor, 5, max_candidates=20,
                                               seed=3, object_pose=pose)
    assert [g.candidate.id for g in warm.ranked] == [g.candidate.id for g in cold.ranked]
    assert [g.prediction['success_probability'] for g in warm.ranked] \
        == pytest.approx([g.prediction['success_probability'] for g in cold.ranked])
    assert warm.n_candidates == cold.n_candidates and warm.dropped == cold.dropped
    # another pose needs only the closures the table lacks
    moved = Pose(pose.position + [0.05, 0.0, 0.0], pose.quaternion, 'world')
    monkeypatch.undo()
    other = pipeline.rank_detailed('box', 'barrett', predictor, 5, max_candidates=20, seed=3,
                                   object_pose=moved)
    assert other.n_candidates > 0
