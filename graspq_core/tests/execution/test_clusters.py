import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.execution.clusters import StopRule, run_cluster
from graspq_core.execution.protocol import TryResult
from graspq_core.types import ExperimentalGrasp, Pose


def _record(score, index=0, cluster='c1/o0/light', group='c1', qa1=0.5):
    return ExperimentalGrasp(
        try_id=f'{cluster}/t{index}', candidate_id=group, cluster_id=cluster, group_id=group,
        try_index=index, object_id='box', variant='light', hand='barrett', object_mass=0.1,
        object_volume=5e-4, orientation_id=0, gravity=np.array([0.0, 0.0, -1.0]),
        estimated_object_pose=Pose.identity(), true_object_pose=Pose.identity(),
        hand_pose=Pose.identity(), metrics={'QA1': qa1, 'QB1': np.nan}, score=score)


@pytest.mark.parametrize('scores, done', [
    ('SS', False), ('SSS', True), ('SSF', False), ('SSFS', True), ('SSFF', False),
    ('SSFFF', True), ('SSFFS', True), ('FFF', True), ('SUS', False), ('SUSS', True),
    ('UUU', True), ('UUS', False), ('SFUSUFU', False), ('SFUSUFUF', True),
    ('SUUUUUUUUU', True),
])
def test_stop_after_three_equal_scores(scores, done):
    names = {'S': 'SUCCESS', 'F': 'FAIL', 'U': 'UNKNOWN'}
    assert StopRule(3, 5).done([names[c] for c in scores]) is done


def test_three_to_five_clusters_end_with_three_equal_scores():
    rule = StopRule(3, 5)
    rng = np.random.default_rng(0)
    for _ in range(200):
        scores = []
        while not rule.done(scores):
            scores.append(str(rng.choice(['SUCCESS', 'FAIL'])))
        assert 3 <= len(scores) <= 5
        assert max(scores.count('SUCCESS'), scores.count('FAIL')) == 3


def test_stop_rule_parsing():
    assert (StopRule.parse('3-5').min_valid, StopRule.parse('3-5').max_valid) == (3, 5)
    assert (StopRule.parse('1').min_valid, StopRule.parse('1').max_valid) == (1, 1)
    assert StopRule.parse('1').done(['FAIL'])
    for bad in ('5-3', 'x', '0-2', '1-2-3'):
        with pytest.raises(InputError):
            StopRule.parse(bad)


def test_run_cluster_follows_the_rule_and_stops_on_cancel():
    script = ['SUCCESS', 'UNKNOWN', 'FAIL', 'SUCCESS', 'SUCCESS', 'FAIL']
    calls = []

    def one(index):
        calls.append(index)
        return TryResult(_record(script[index], index), 1.0, [])

    results = run_cluster(one, StopRule(3, 5))
    assert [r.record.score for r in results] == script[:5]
    assert calls == [0, 1, 2, 3, 4]

    def cancelled(index):
        return TryResult(_record('UNKNOWN', index), 0.5, [], cancelled=True)

    assert len(run_cluster(cancelled, StopRule(3, 5))) == 1
