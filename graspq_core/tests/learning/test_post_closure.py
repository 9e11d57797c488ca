"""The post-closure verdict: predict after step 5 from the closed grasp, release below a
threshold."""

import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.learning import GraspSuccessPredictor
from graspq_core.learning.datasets import feature_names
from graspq_core.learning.post_closure import PostClosureGate, post_closure_features
from graspq_core.learning.synthetic import synthetic_campaign


@pytest.fixture(scope='module')
def predictor():
    table = synthetic_campaign(n_objects=4, candidates_per_object=6, seed=5)
    return GraspSuccessPredictor(classifier='logreg', features='QFOG', source='try',
                                 grid='none', n_splits=3).fit(table)


class _Record:
    """The fields of an ExperimentalGrasp that step 5 has filled in."""

    def __init__(self, contacts=('c',)):
        self.contacts = list(contacts)
        self.metrics = {'QA1': 0.4, 'QA2': 3.0, 'QA3': 0.2, 'QB1': 0.7, 'QB2': 0.05,
                        'QB3': 0.8, 'QC1': 0.02, 'QC2': 0.05, 'QD1': 0.9, 'QD2': float('nan')}
        self.force_closure = True
        self.object_mass, self.object_volume = 0.3, 4e-4
        self.gravity = np.array([0.0, 0.0, -1.0])


def test_features_are_what_a_qfog_model_reads():
    features = post_closure_features(_Record())
    assert set(features) == set(feature_names('QFOG'))
    assert features['force_closure'] is True and features['gravity_z'] == -1.0
    assert np.isnan(features['QD2'])   # undefined metrics stay NaN (imputed by the model)


def test_gate_aborts_below_its_threshold_only(predictor):
    p = predictor.predict_grasps(post_closure_features(_Record()))[0]['success_probability']
    never = PostClosureGate(predictor, 0.0)
    assert never(_Record()) is False and never.last['success_probability'] == pytest.approx(p)
    assert PostClosureGate(predictor, 1.0)(_Record()) is (p < 1.0)
    assert PostClosureGate(predictor, p + 1e-9)(_Record()) is True
    assert PostClosureGate(predictor, max(p - 1e-9, 0.0))(_Record()) is False
    empty = PostClosureGate(predictor, 1.0)
    assert empty(_Record(contacts=())) is False and empty.last is None
    with pytest.raises(InputError, match='threshold'):
        PostClosureGate(predictor, 1.5)(_Record())
