"""Model files without pickle: a directory holding ``model.skops`` and ``card.json``.

``model.skops`` (skops.io) holds only the fitted scikit-learn sub-models, as a dict task -> model.
It is loaded with an explicit allow list (:data:`TRUSTED_TYPES`): skops reconstructs objects from a
schema and never unpickles, and any type outside the list refuses the file before anything is
built. ``card.json`` is the model card: predictor parameters, features, the single-metric baseline
rules, training counts (objects, hands, tries, Robust / Fragile / Futile groups), date, scores, and
the SHA-256 of ``model.skops`` (a mismatch means a corrupt or swapped file).

Every failure to read a model (missing, corrupt, foreign, wrong schema) raises
:class:`graspq_core.errors.InputError` with one line saying what is wrong.
"""

from typing import TYPE_CHECKING, Any
import hashlib
import json
import os
import zipfile
from importlib import resources

import numpy as np
import sklearn

from graspq_core.errors import InputError

if TYPE_CHECKING:
    from graspq_core.learning.predictor import GraspSuccessPredictor

FORMAT = 'graspq-success-model'
FORMAT_VERSION = 1
MODEL_FILE = 'model.skops'
CARD_FILE = 'card.json'

#: types skops may build beyond its own defaults: those the zoo's pipelines and the calibration use
TRUSTED_TYPES = (
    'graspq_core.learning.zoo.SubsampledGP',
    'numpy.dtype',
    'sklearn.calibration._CalibratedClassifier',
    'sklearn.calibration._SigmoidCalibration',
    'sklearn.ensemble._hist_gradient_boosting.predictor.TreePredictor',
    'sklearn.gaussian_process._gpc._BinaryGaussianProcessClassifierLaplace',
    'sklearn.gaussian_process.kernels.ConstantKernel',
    'sklearn.gaussian_process.kernels.Product',
    'sklearn.gaussian_process.kernels.RBF',
    'sklearn.metrics._dist_metrics.EuclideanDistance64',
    'sklearn.neighbors._ball_tree.BallTree',
    'sklearn.neighbors._kd_tree.KDTree',
    'sklearn.neural_network._stochastic_optimizers.AdamOptimizer',
    'sklearn.tree._tree.Tree',
)
_PARAMS = ('classifier', 'features', 'source', 'label_by', 'cv_split', 'grid', 'calibration',
           'n_splits', 'candidates', 'seed')
#: written since, read with their default when a card predates them
_LATER_PARAMS = ('scoring',)


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, (np.ndarray, tuple, set)):
        return list(value)
    return str(value)


def _clean(value):
    """JSON-ready copy: NaN -> None so that the card is strict JSON."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def _sha256(path):
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 20), b''):
            h.update(block)
    return h.hexdigest()


def model_card(predictor, scores=None, extra=None):
    """The model card dict of a fitted predictor (``scores``: e.g. held-out test scores)."""
    from graspq_core.learning.predictor import GraspSuccessPredictor, TASKS
    if not isinstance(predictor, GraspSuccessPredictor) or not hasattr(predictor, 'models_'):
        raise InputError('only a fitted GraspSuccessPredictor can be saved')
    params = predictor.get_params()
    card = {
        'format': FORMAT,
        'format_version': FORMAT_VERSION,
        'created': predictor.fitted_at_,
        'sklearn_version': sklearn.__version__,
        'params': {k: params[k] for k in _PARAMS + _LATER_PARAMS},
        'features': list(predictor.features_),
        'tasks': list(TASKS),
        'model_info': predictor.model_info_,
        'single_metric_rules': {k: r.to_dict() for k, r in predictor.single_metric_rules_.items()},
        'best_single_metric': predictor.best_single_metric_,
        'training': predictor.training_summary_,
        'synthetic': bool(predictor.training_summary_.get('synthetic', False)),
        'scores': scores or {},
    }
    card.update(extra or {})
    return _clean(card)


def save_model(predictor: 'GraspSuccessPredictor', path: 'str | os.PathLike[str]',
               scores: dict | None = None, extra: dict | None = None) -> dict[str, Any]:
    """Write a fitted predictor to the directory ``path`` (created; files replaced).

    Returns
    -------
    card : dict, the model card written
    """
    import skops.io as sio
    card = model_card(predictor, scores, extra)
    os.makedirs(path, exist_ok=True)
    model_path = os.path.join(path, MODEL_FILE)
    sio.dump(dict(predictor.models_), model_path, compression=zipfile.ZIP_DEFLATED)
    card['model_sha256'] = _sha256(model_path)
    with open(os.path.join(path, CARD_FILE), 'w') as f:
        json.dump(card, f, indent=2, default=_json_default, allow_nan=False)
    return card


def read_card(path):
    """The model card of the model directory ``path``, checked for the expected schema."""
    if not os.path.isdir(path):
        if os.path.exists(path):
            raise InputError(f'{path}: a model is a directory with {MODEL_FILE} and {CARD_FILE}, '
                             'not a single file')
        raise InputError(f'{path}: no such model directory')
    card_path = os.path.join(path, CARD_FILE)
    if not os.path.isfile(card_path):
        raise InputError(f'{path}: no {CARD_FILE} (not a graspq model)')
    try:
        with open(card_path, 'rb') as f:
            card = json.loads(f.read().decode('utf-8'))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
        raise InputError(f'{card_path}: not valid JSON') from None
    if not isinstance(card, dict) or card.get('format') != FORMAT:
        raise InputError(f'{card_path}: not a graspq model card (format is not {FORMAT!r})')
    if card.get('format_version') != FORMAT_VERSION:
        raise InputError(f'{card_path}: model format version {card.get("format_version")!r} is '
                         f'not supported (expected {FORMAT_VERSION})')
    need = {'params': dict, 'features': list, 'tasks': list, 'model_info': dict,
            'single_metric_rules': dict, 'best_single_metric': str, 'training': dict,
            'model_sha256': str}
    for key, kind in need.items():
        if not isinstance(card.get(key), kind):
            raise InputError(f'{card_path}: model card field {key!r} is missing or malformed')
    if not all(isinstance(f, str) for f in card['features']) or not card['features']:
        raise InputError(f'{card_path}: model card features must be a non-empty list of names')
    if not isinstance(card['params'], dict) or set(_PARAMS) - set(card['params']):
        raise InputError(f'{card_path}: model card params are incomplete')
    return card


def _load_models(model_path, expected_tasks):
    import skops.io as sio
    try:
        untrusted = sio.get_untrusted_types(file=model_path)
    except Exception as exc:  # noqa: BLE001 - skops raises many kinds on a file not its format
        raise InputError(f'{model_path}: not a readable skops model file '
                         f'({type(exc).__name__})') from None
    foreign = sorted(set(untrusted) - set(TRUSTED_TYPES))
    if foreign:
        raise InputError(f'{model_path}: refuses to load untrusted type {foreign[0]}'
                         + (f' (and {len(foreign) - 1} more)' if len(foreign) > 1 else ''))
    try:
        models = sio.load(model_path, trusted=list(untrusted))
    except Exception as exc:  # noqa: BLE001 - as above, for a file whose content is broken
        raise InputError(f'{model_path}: corrupt skops model file ({type(exc).__name__})') from None
    if not isinstance(models, dict) or sorted(models) != sorted(expected_tasks):
        raise InputError(f'{model_path}: does not hold the sub-models {", ".join(expected_tasks)}')
    for task, model in models.items():
        if not (hasattr(model, 'predict_proba') and hasattr(model, 'classes_')):
            raise InputError(f'{model_path}: sub-model {task!r} is not a fitted classifier')
    return models


def load_model(path: 'str | os.PathLike[str]') -> 'GraspSuccessPredictor':
    """Read a model directory into a fitted :class:`GraspSuccessPredictor`."""
    from graspq_core.learning.evaluation import ThresholdRule
    from graspq_core.learning.predictor import GraspSuccessPredictor, TASKS
    card = read_card(path)
    model_path = os.path.join(path, MODEL_FILE)
    if not os.path.isfile(model_path):
        raise InputError(f'{path}: no {MODEL_FILE}')
    if _sha256(model_path) != card['model_sha256']:
        raise InputError(f'{model_path}: checksum differs from the model card (corrupt or '
                         'replaced file)')
    if sorted(card['tasks']) != sorted(TASKS):
        raise InputError(f'{path}: model card tasks are not {", ".join(TASKS)}')
    models = _load_models(model_path, TASKS)
    params = dict(card['params'])
    for key in ('features', 'candidates'):
        if isinstance(params[key], list):
            params[key] = tuple(params[key])
    try:
        predictor = GraspSuccessPredictor(**params)
        predictor.features_ = tuple(card['features'])
        predictor.n_features_in_ = len(predictor.features_)
        predictor.models_ = models
        predictor.model_info_ = card['model_info']
        predictor.single_metric_rules_ = {k: ThresholdRule.from_dict(v)
                                          for k, v in card['single_metric_rules'].items()}
        predictor.best_single_metric_ = card['best_single_metric']
        predictor.training_summary_ = card['training']
        predictor.fitted_at_ = card.get('created')
        predictor.card_ = card
    except (TypeError, ValueError, AttributeError):
        raise InputError(f'{path}: model card does not match the predictor') from None
    if predictor.best_single_metric_ not in predictor.single_metric_rules_:
        raise InputError(f'{path}: model card names an unknown best single metric')
    for task, model in models.items():
        n_in = getattr(model, 'n_features_in_', predictor.n_features_in_)
        if n_in != predictor.n_features_in_:
            raise InputError(f'{path}: sub-model {task!r} expects {n_in} features, the card '
                             f'lists {predictor.n_features_in_}')
    return predictor


def default_model_path():
    """Directory of the model shipped with graspq_core (may not exist before one is trained)."""
    return str(resources.files('graspq_core') / 'data' / 'models' / 'default')


def post_closure_model_path():
    """Directory of the shipped post-closure model (trained on the grasps closed at step 5)."""
    return str(resources.files('graspq_core') / 'data' / 'models' / 'post_closure')


def load_default_predictor():
    """The shipped default predictor; InputError saying how to get one when it is absent."""
    path = default_model_path()
    if not os.path.isfile(os.path.join(path, CARD_FILE)):
        raise InputError(f'no default success model is installed at {path}; train one with '
                         '`graspq train --data DIR --out MODEL` and pass MODEL explicitly')
    return load_model(path)
