import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.learning import datasets, splits, zoo
from graspq_core.labels import binary_labels


@pytest.fixture(scope='module')
def small_xy(syn_table):
    # three objects, every third try: small enough for the GP's O(n^3) fit
    sub = syn_table[syn_table['object_id'].isin(['syn_obj_00', 'syn_obj_01', 'syn_obj_02'])]
    sub = sub.iloc[::3].reset_index(drop=True)
    X = datasets.feature_matrix(sub, 'QM')
    X[::17, 2] = np.nan  # undefined metrics must be imputed
    return sub, X, binary_labels(sub['score'])


@pytest.mark.parametrize('name', zoo.CLASSIFIERS)
def test_every_classifier_fits_and_predicts(small_xy, name):
    _, X, y = small_xy
    model = zoo.fit_quietly(zoo.make_classifier(name), X, y)
    pred = model.predict(X)
    proba = model.predict_proba(X)
    assert pred.shape == y.shape and set(pred) <= {0, 1}
    assert proba.shape == (len(y), 2) and np.allclose(proba.sum(1), 1)
    # the synthetic rule is learnable: every model beats the majority class on its training data
    assert np.mean(pred == y) > max(y.mean(), 1 - y.mean())


def test_thesis_defaults():
    assert zoo.make_classifier('knn').named_steps['clf'].get_params()['n_neighbors'] == 5
    assert zoo.make_classifier('knn').named_steps['clf'].weights == 'distance'
    tree = zoo.make_classifier('tree').named_steps['clf']
    assert tree.max_depth == 5 and tree.criterion == 'gini'
    lr = zoo.make_classifier('logreg').named_steps['clf']
    assert lr.C == 1.0 and lr.l1_ratio == 1.0
    assert zoo.param_grid('knn')['clf__n_neighbors'] == list(range(1, 21))


def test_tune_searches_grid(small_xy):
    sub, X, y = small_xy
    folds = splits.cv_folds(sub, 'objects', 3)
    model, info = zoo.tune('knn', X, y, folds, grid='small')
    assert info['params']['clf__n_neighbors'] in (3, 5, 9)
    assert 0 < info['cv_score'] <= 1
    assert model.predict(X).shape == y.shape


def test_unknown_classifier():
    with pytest.raises(InputError, match='unknown classifier'):
        zoo.make_classifier('forest')
    with pytest.raises(InputError):
        zoo.param_grid('knn', 'huge')
