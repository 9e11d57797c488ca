"""The candidate registry: every id a ranking hands out is rebuilt by id alone, closed as it was
ranked, and drawn, whatever generated it (here the thesis sampler's random method, which
`graspq render`'s own regeneration with the default rays would not find)."""

import numpy as np
import pytest

from graspq_core import candidate_registry as registry
from graspq_core.candidates import CandidateParams
from graspq_core.errors import InputError
from graspq_core.learning import GraspSuccessPredictor
from graspq_core.learning.synthetic import synthetic_campaign
from graspq_core.ranking import GraspPipeline


@pytest.fixture
def private_registry(tmp_path, monkeypatch):
    monkeypatch.setattr(registry, 'registry_dir', lambda: tmp_path)
    return tmp_path


@pytest.fixture(scope='module')
def ranking():
    predictor = GraspSuccessPredictor(classifier='logreg', grid='none', n_splits=3).fit(
        synthetic_campaign(n_objects=4, candidates_per_object=6, seed=2))
    pipeline = GraspPipeline(CandidateParams(method='random'), tables=False)
    return pipeline, predictor


def test_handed_out_ids_are_rebuilt_as_ranked_and_drawn(private_registry, ranking, tmp_path):
    from graspq_core.render_ranking import entry_for, rebuild_closure, render_ranking
    pipeline, predictor = ranking
    result = pipeline.rank_detailed('box', 'barrett', predictor, max_grasps=3, max_candidates=16,
                                    seed=5)
    assert result.ranked
    assert sorted(p.stem for p in private_registry.glob('*.json')) == \
        sorted(g.candidate.id for g in result.ranked)
    obj, hand = pipeline.object('box'), pipeline.hand('barrett')
    for g in result.ranked:
        item = entry_for(g.candidate.id, 'box', 'barrett')
        with rebuild_closure(item, obj, hand) as (candidate, closure, offset, _):
            # the same closure: from the same pose, with the same contacts
            assert offset is not None and offset < 1e-6
            assert closure.status == 'ok'
            assert len(closure.grasp.contacts) == len(g.closure.grasp.contacts)
            np.testing.assert_allclose(closure.grasp.hand_pose.position,
                                       g.candidate.pose.position, atol=1e-6)
    out = tmp_path / 'ranked.png'
    summary = render_ranking([(g.rank, g.candidate.id, g.prediction['success_probability'])
                              for g in result.ranked], 'box', 'barrett', str(out),
                             size=(160, 120))
    assert out.stat().st_size > 1000 and [s['rank'] for s in summary] == \
        [g.rank for g in result.ranked]
    import matplotlib.image
    height, width = matplotlib.image.imread(str(out)).shape[:2]
    assert width == 160 * len(result.ranked)   # side by side


def test_unknown_or_mismatched_ids_are_refused_in_one_line(private_registry, ranking):
    from graspq_core.render_ranking import entry_for
    with pytest.raises(InputError, match='was not handed out by a ranking'):
        entry_for('no-such-id')
    pipeline, predictor = ranking
    ranked = pipeline.rank_detailed('box', 'barrett', predictor, max_grasps=1,
                                    max_candidates=16, seed=5).ranked
    with pytest.raises(InputError, match="handed out for object 'box'"):
        entry_for(ranked[0].candidate.id, 'mug', 'barrett')
    assert registry.lookup('../etc/passwd') is None   # not a path: named by its digest
