"""The table sampler (graspq_core.candidates.table): hands above the support by construction,
shaped and turned to the object, and closings that reach and touch it."""

from collections import Counter

import numpy as np
import pybullet as pb
import pytest
from scipy.spatial.transform import Rotation

from graspq_core.candidates import CandidateParams, generate_candidates, resting_on
from graspq_core.closure import close_candidate
from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.hands.bullet import HandBody
from graspq_core.objects import load_object


def _params(obj, orientation, **fields):
    return resting_on(CandidateParams(**{'max_candidates': 60, **fields}), obj, orientation)


def _lowest_link(hand, candidate, rest):
    """m: the lowest point of the pre-grasp hand's links above the support plane z = 0 of the
    object resting in ``rest`` ((4, 4), world <- object; world z up)."""
    client = pb.connect(pb.DIRECT)
    try:
        body = HandBody(hand, client)
        pose = rest @ candidate.pose.matrix()
        quaternion = Rotation.from_matrix(pose[:3, :3]).as_quat()
        # a fixed base is placed by its inertial frame
        com = np.asarray(pb.getDynamicsInfo(body.body, -1, physicsClientId=client)[3])
        body.place((pose[:3, 3] + pose[:3, :3] @ com).tolist(), quaternion.tolist())
        body.reset(candidate.preshape)
        return min(pb.getAABB(body.body, link, physicsClientId=client)[0][2]
                   for link in range(-1, pb.getNumJoints(body.body, physicsClientId=client)))
    finally:
        pb.disconnect(client)


@pytest.mark.parametrize('object_id, orientation', [('bottle', 0), ('bottle', 1), ('mug', 0),
                                                    ('lemon', 0)])
@pytest.mark.parametrize('hand_name', ['barrett', 'sdh'])
def test_every_pregrasp_hand_is_above_the_support(object_id, orientation, hand_name):
    obj, hand = load_object(object_id), load_hand(hand_name)
    params = _params(obj, orientation)
    up = np.asarray(params.up)
    rest = np.array(obj.stable_poses()[orientation][0], float)
    rest[2, 3] -= float((np.asarray(obj.mesh.vertices) @ rest[:3, :3].T + rest[:3, 3])[:, 2].min())
    cands = generate_candidates(obj, hand, params, seed=0)
    assert len(cands) == 60
    for c in cands:
        # pybullet's bounding boxes are 1 mm wider than the links
        assert _lowest_link(hand, c, rest) >= params.support_margin - 1.5e-3, c.id
        assert c.approach['direction'] @ up <= 1e-6          # no approach rises
        assert c.approach['support_margin'] == params.support_margin
        assert c.preshape_index == -1 and set(c.preshape) <= set(hand.joint_names)


def test_approaches_come_from_above_and_the_sides_with_level_fingers():
    obj, hand = load_object('box'), load_hand('barrett')
    params = _params(obj, 0, max_candidates=None)
    cands = generate_candidates(obj, hand, params, seed=0)
    kinds = Counter(c.approach['kind'] for c in cands)
    assert set(kinds) == {'top', 'side', 'oblique'}
    up = np.asarray(params.up)
    for c in cands:
        d = c.approach['direction']
        if c.approach['kind'] == 'top':
            assert d @ up == pytest.approx(-1.0)
        elif c.approach['kind'] == 'side':
            assert d @ up == pytest.approx(0.0, abs=1e-9)
            assert c.approach['spread'] == 'opposed'   # fingers beside each other, not below


def test_the_same_seed_gives_the_same_candidates_and_ids():
    obj, hand = load_object('mug'), load_hand('sdh')
    a = generate_candidates(obj, hand, _params(obj, 0), seed=3)
    b = generate_candidates(obj, hand, _params(obj, 0), seed=3)
    c = generate_candidates(obj, hand, _params(obj, 0), seed=4)
    assert [x.id for x in a] == [x.id for x in b] == sorted(x.id for x in a)
    assert all(np.array_equal(x.pose.quaternion, y.pose.quaternion) for x, y in zip(a, b))
    assert {x.id for x in a} != {x.id for x in c}
    thesis = generate_candidates(obj, hand, CandidateParams(sampler='thesis', max_candidates=60))
    assert not {x.id.split('-')[0] for x in a} & {x.id.split('-')[0] for x in thesis}


@pytest.mark.parametrize('hand_name', ['barrett', 'sdh'])
def test_most_table_candidates_close_on_the_object(hand_name):
    obj, hand = load_object('bottle'), load_hand(hand_name)
    cands = generate_candidates(obj, hand, _params(obj, 0, max_candidates=30), seed=1)
    statuses = Counter(close_candidate(obj, hand, c, 0).status for c in cands)
    assert statuses['in_collision'] == 0
    assert statuses['ok'] >= 0.6 * len(cands), statuses


def test_a_hand_coming_down_stops_above_the_table():
    obj, hand = load_object('lemon'), load_hand('barrett')
    params = _params(obj, 0, max_candidates=None)
    tops = [c for c in generate_candidates(obj, hand, params, seed=0)
            if c.approach['kind'] == 'top'][:6]
    assert tops
    for c in tops:
        r = close_candidate(obj, hand, c, 0)
        assert r.status != 'in_collision', r.info   # the table stopped it, it did not dig in


def test_bad_table_settings_are_refused():
    for bad in ({'support_margin': -0.01}, {'pregrasp_clearance': ()}, {'n_azimuths': 0},
                {'elevations': (2.0,)}, {'heights': (1.2,)}, {'sampler': 'magic'}):
        with pytest.raises(InputError):
            CandidateParams(**bad).validate()


@pytest.mark.parametrize('object_id, hand_name', [('mug', 'sdh'), ('box', 'barrett')])
def test_the_rankings_support_filter_keeps_every_table_candidate(object_id, hand_name):
    """The filter and the sampler measure the same hand: none of its candidates is below."""
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    pipeline = GraspPipeline(tables=False)
    with pipeline.reachability(object_id, hand_name) as checker:
        pose = Pose.from_matrix(checker.world.resting_pose(0), 'world')
    kept, below = pipeline.generate_counted(object_id, hand_name, 80, 0, pose)
    assert below == 0 and len(kept) == 80
