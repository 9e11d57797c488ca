import json
import os
import pickle

import numpy as np
import pytest
import skops.io as sio

from graspq_core.errors import InputError
from graspq_core.learning import persistence
from graspq_core.learning.persistence import load_model, save_model


@pytest.fixture(scope='module')
def saved(fitted_predictor, tmp_path_factory):
    path = str(tmp_path_factory.mktemp('model') / 'm')
    card = save_model(fitted_predictor, path, scores={'test': {'accuracy': 0.5}})
    return path, card


def _copy(saved, tmp_path):
    import shutil
    dst = str(tmp_path / 'copy')
    shutil.copytree(saved[0], dst)
    return dst


def _rehash(path):
    card_path = os.path.join(path, 'card.json')
    card = json.load(open(card_path))
    card['model_sha256'] = persistence._sha256(os.path.join(path, 'model.skops'))
    json.dump(card, open(card_path, 'w'))


def test_round_trip_identical_predictions(saved, fitted_predictor, syn_table):
    loaded = load_model(saved[0])
    X = fitted_predictor.table_matrix(syn_table)
    for mode in ('two_step', 'direct'):
        assert np.array_equal(loaded.predict_proba(X, mode=mode),
                              fitted_predictor.predict_proba(X, mode=mode))
    assert np.array_equal(loaded.predict_success_proba(X),
                          fitted_predictor.predict_success_proba(X))
    assert loaded.features_ == fitted_predictor.features_
    assert loaded.best_single_metric_ == fitted_predictor.best_single_metric_
    expected = fitted_predictor.score_table(syn_table)['binary']
    assert loaded.score_table(syn_table)['binary'] == expected


def test_model_card_contents(saved):
    card = json.load(open(os.path.join(saved[0], 'card.json')))
    assert card['format'] == persistence.FORMAT
    assert card['features'] == ['QA1', 'QB1', 'QB2', 'QB3', 'QC2', 'QD1', 'QD2']
    assert len(card['training']['objects']) == 4 and card['training']['hands'] == ['barrett', 'sdh']
    assert card['training']['n'] > 0 and card['created']
    assert card['scores']['test']['accuracy'] == 0.5
    assert card['model_info']['binary']['classifier'] == 'tree'


class _Payload:
    """Unpickling this would create the sentinel file."""

    def __init__(self, sentinel):
        self.sentinel = sentinel

    def __reduce__(self):
        return (open, (self.sentinel, 'w'))


def test_code_executing_pickle_is_refused(saved, tmp_path):
    path = _copy(saved, tmp_path)
    sentinel = tmp_path / 'pwned'
    with open(os.path.join(path, 'model.skops'), 'wb') as f:
        f.write(pickle.dumps(_Payload(str(sentinel))))
    _rehash(path)
    with pytest.raises(InputError, match='not a readable skops model file'):
        load_model(path)
    assert not sentinel.exists()


def test_random_binary_and_truncated_file(saved, tmp_path):
    path = _copy(saved, tmp_path)
    model_file = os.path.join(path, 'model.skops')
    data = open(model_file, 'rb').read()
    with open(model_file, 'wb') as f:
        f.write(data[: len(data) // 2])
    with pytest.raises(InputError, match='checksum'):
        load_model(path)
    _rehash(path)
    with pytest.raises(InputError, match='skops model file'):
        load_model(path)
    with open(model_file, 'wb') as f:
        f.write(np.random.default_rng(0).bytes(4096))
    _rehash(path)
    with pytest.raises(InputError, match='skops model file'):
        load_model(path)


class Foreign:
    """A type that is not on the allow list."""


def test_untrusted_type_is_refused(saved, tmp_path):
    path = _copy(saved, tmp_path)
    models = {k: Foreign() for k in ('binary', 'fragile', 'robust', 'three')}
    sio.dump(models, os.path.join(path, 'model.skops'))
    _rehash(path)
    with pytest.raises(InputError, match='untrusted type .*Foreign'):
        load_model(path)


@pytest.mark.parametrize('content,match', [
    (b'{not json', 'not valid JSON'),
    (b'\xff\xfe\x00garbage', 'not valid JSON'),
    (json.dumps({'format': 'something-else'}).encode(), 'not a graspq model card'),
    (json.dumps([1, 2, 3]).encode(), 'not a graspq model card'),
    (json.dumps({'format': persistence.FORMAT, 'format_version': 99}).encode(), 'version'),
    (json.dumps({'format': persistence.FORMAT, 'format_version': 1}).encode(), 'missing'),
])
def test_bad_card(saved, tmp_path, content, match):
    path = _copy(saved, tmp_path)
    with open(os.path.join(path, 'card.json'), 'wb') as f:
        f.write(content)
    with pytest.raises(InputError, match=match):
        load_model(path)


def test_wrong_card_features(saved, tmp_path):
    path = _copy(saved, tmp_path)
    card_path = os.path.join(path, 'card.json')
    card = json.load(open(card_path))
    card['features'] = ['QA1', 'QB1']
    json.dump(card, open(card_path, 'w'))
    with pytest.raises(InputError, match='expects 7 features'):
        load_model(path)


def test_not_a_directory(tmp_path):
    f = tmp_path / 'model.pkl'
    f.write_bytes(pickle.dumps({'a': 1}))
    with pytest.raises(InputError, match='is a directory|not a single file'):
        load_model(str(f))
    with pytest.raises(InputError, match='no such model'):
        load_model(str(tmp_path / 'absent'))
    with pytest.raises(InputError, match='no card.json'):
        load_model(str(tmp_path))


def test_default_model(monkeypatch, tmp_path, saved):
    assert persistence.default_model_path().replace(os.sep, '/').endswith(
        'graspq_core/data/models/default')
    monkeypatch.setattr(persistence, 'default_model_path', lambda: str(tmp_path / 'none'))
    with pytest.raises(InputError, match='no default success model'):
        persistence.load_default_predictor()
    monkeypatch.setattr(persistence, 'default_model_path', lambda: saved[0])
    assert persistence.load_default_predictor().features_[0] == 'QA1'


def test_a_gradient_boosted_model_round_trips_and_breaks_its_calibration_ties(tmp_path):
    from graspq_core.learning.predictor import GraspSuccessPredictor
    from graspq_core.learning.synthetic import synthetic_campaign
    table = synthetic_campaign(n_objects=4, candidates_per_object=5, seed=1)
    model = GraspSuccessPredictor(classifier='hgb', features='QFOG', source='candidate',
                                  grid='none', n_splits=2, calibration='isotonic').fit(table)
    save_model(model, str(tmp_path / 'm'))
    loaded = load_model(str(tmp_path / 'm'))
    X = model.table_matrix(table)
    assert np.array_equal(model.predict_success_proba(X), loaded.predict_success_proba(X))
    # isotonic calibration answers in steps; the model's own score orders within a step
    p, score = loaded.predict_success_proba(X), loaded.predict_ranking_score(X)
    distinct = len(np.unique(np.round(X, 12), axis=0))
    assert len(np.unique(p)) < len(np.unique(score)) <= distinct
    assert len(np.unique(score)) > 0.5 * distinct
