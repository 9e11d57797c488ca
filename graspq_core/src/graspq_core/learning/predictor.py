"""``GraspSuccessPredictor``: the Robust / Fragile / Futile two-step model (thesis 5.6.4), a direct
three-class model and a binary success model, with calibrated probabilities.

Four sub-models are fitted on a try table, each a classifier from :mod:`graspq_core.learning.zoo`
(chosen by grouped CV when ``classifier='auto'``) wrapped in ``CalibratedClassifierCV``:

- ``binary``: P(success) of one try,
- ``fragile``: step 1, P(Fragile) against homogeneous (Robust or Futile),
- ``robust``: step 2, P(Robust | homogeneous), trained on homogeneous groups only,
- ``three``: direct three-class model.

Two-step class probabilities: P(F) = p1, P(R) = (1 - p1) p2, P(Fu) = (1 - p1)(1 - p2), columns in
:data:`graspq_core.constants.CLASSES` order (ROBUST, FRAGILE, FUTILE).
"""

import datetime
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator
from sklearn.calibration import CalibratedClassifierCV
from sklearn.dummy import DummyClassifier

from graspq_core.errors import InputError
from graspq_core.learning import datasets, evaluation, splits, zoo
from graspq_core.constants import CLASSES

TASKS = ('binary', 'fragile', 'robust', 'three')
AUTO_CANDIDATES = ('logreg', 'knn', 'tree', 'svm', 'mlp')
#: what the hyper-parameter and classifier search may maximise
SCORINGS = ('accuracy', 'roc_auc', 'neg_log_loss')


class GraspSuccessPredictor(BaseEstimator):
    """Predict whether grasps hold from their metrics (and context).

    Parameters
    ----------
    classifier : one of :data:`graspq_core.learning.zoo.CLASSIFIERS`, or ``'auto'`` (best of
      ``candidates`` by grouped CV ``scoring``, chosen per task)
    features : signal name (``'QM'``, ``'QMO'``, ``'QMG'``, ``'QMOG'``) or column names
    source : ``'try'`` (metrics of the executed grasp) or ``'candidate'`` (``cand_*`` columns, what
      a ranking service knows before execution); the model's feature names are the bare names
    label_by : ``'group_id'`` (candidate over weights and gravity, thesis 5.6) or ``'cluster_id'``
    cv_split : how CV folds inside ``fit`` are grouped (:data:`graspq_core.learning.splits.SPLITS`)
    grid : ``'full'``, ``'small'`` or ``'none'`` (:func:`graspq_core.learning.zoo.param_grid`)
    calibration : ``'sigmoid'`` or ``'isotonic'``
    n_splits : int, CV folds used for the search and the calibration
    candidates : classifiers tried by ``'auto'``
    scoring : what the search maximises: ``'accuracy'`` (thesis 5.3), ``'roc_auc'`` (the order
      of the predictions: what a ranking needs; a shallow tree of the same accuracy answers a
      handful of distinct probabilities, and its ties rank at random) or ``'neg_log_loss'``.
      The three-class task uses the one-vs-rest AUC for ``'roc_auc'``
    seed : int
    """

    def __init__(self, classifier='auto', features='QM', source='try', label_by='group_id',
                 cv_split='groups', grid='full', calibration='sigmoid', n_splits=5,
                 candidates=AUTO_CANDIDATES, scoring='accuracy', seed=0):
        self.classifier = classifier
        self.features = features
        self.source = source
        self.label_by = label_by
        self.cv_split = cv_split
        self.grid = grid
        self.calibration = calibration
        self.n_splits = n_splits
        self.candidates = candidates
        self.scoring = scoring
        self.seed = seed

    # -- fitting ---------------------------------------------------------------------------------
    def fit(self, table: pd.DataFrame,
            progress: Callable[[str], object] | None = None) -> 'GraspSuccessPredictor':
        """Fit the four sub-models and the single-metric baselines on a try table.

        Parameters
        ----------
        table : DataFrame in the ``tries.csv`` format (UNKNOWN tries are dropped)
        progress : callable(str) or None, told which task / classifier is being fitted

        Returns
        -------
        self
        """
        if self.label_by not in ('group_id', 'cluster_id'):
            raise InputError(f"label_by must be 'group_id' or 'cluster_id', got {self.label_by!r}")
        if self.calibration not in ('sigmoid', 'isotonic'):
            raise InputError(f"calibration must be 'sigmoid' or 'isotonic', "
                             f"got {self.calibration!r}")
        if self.scoring not in SCORINGS:
            raise InputError(f"scoring must be one of {', '.join(SCORINGS)}, got {self.scoring!r}")
        names = list(self.candidates) if self.classifier == 'auto' else [self.classifier]
        if not names:
            raise InputError("classifier='auto' needs at least one name in candidates")
        for name in names:
            zoo.param_grid(name, self.grid)  # fail early on a bad name
        table = datasets.prepare(table)
        self.features_ = tuple(datasets.feature_names(self.features))
        self.n_features_in_ = len(self.features_)
        X = datasets.feature_matrix(table, self.features_, self.source)
        self.models_, self.model_info_ = {}, {}
        for task in TASKS:
            y, keep = evaluation.target_labels(table, task, self.label_by)
            sub = table[keep].reset_index(drop=True)
            model, info = self._fit_task(task, X[keep], y[keep], sub, names, progress)
            self.models_[task] = model
            self.model_info_[task] = info
        self.single_metric_rules_ = evaluation.fit_single_metric_rules(table, self.source)
        self.best_single_metric_ = evaluation.best_rule(self.single_metric_rules_)
        self.training_summary_ = datasets.summary(table)
        self.fitted_at_ = datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')
        return self

    def _fit_task(self, task, X, y, table, names, progress):
        info = {'n': int(len(y)), 'classes': sorted(str(c) for c in np.unique(y))}
        if len(y) == 0 or len(np.unique(y)) < 2:
            # nothing to separate: answer the prior (and say so in the card)
            model = DummyClassifier(strategy='prior')
            model.fit(X if len(y) else np.zeros((1, X.shape[1])), y if len(y) else [0])
            info.update(classifier='constant', cv_score=float('nan'), cv_std=float('nan'),
                        params={}, calibrated=False)
            return model, info
        all_folds = splits.cv_folds(table, self.cv_split, self.n_splits, self.seed, y=y)
        folds = splits.check_folds_have_classes(all_folds, y)
        best: tuple | None = None
        n_classes = len(np.unique(y))
        for name in names:
            if progress:
                progress(f'{task}: {name}')
            scoring = 'roc_auc_ovr' if self.scoring == 'roc_auc' and n_classes > 2 \
                else self.scoring
            model, search = zoo.tune(name, X, y, folds, self.grid, scoring=scoring,
                                     seed=self.seed, features=self.features_)
            score = search['cv_score'] if np.isfinite(search['cv_score']) else -1.0
            if best is None or score > best[0]:
                best = (score, name, model, search)
        assert best is not None  # fit() refuses an empty list of names
        _, name, model, search = best
        info.update(classifier=name, cv_score=search['cv_score'], cv_std=search['cv_std'],
                    params=search['params'])
        # out-of-fold calibration needs folds that partition the rows and whose training sides
        # see every class; otherwise fall back to the ensemble over the usable folds
        ensemble_folds = [(tr, te) for tr, te in folds if len(np.unique(y[te])) == n_classes]
        if len(folds) == len(all_folds) and len(folds) >= 2:
            calibrated = CalibratedClassifierCV(zoo.clone_classifier(model),
                                                method=self.calibration, cv=folds, ensemble=False)
            info['calibrated'] = 'out-of-fold'
        elif len(ensemble_folds) >= 2:
            calibrated = CalibratedClassifierCV(zoo.clone_classifier(model),
                                                method=self.calibration, cv=ensemble_folds,
                                                ensemble=True)
            info['calibrated'] = 'ensemble'
        else:
            calibrated = None
            info['calibrated'] = False
        if calibrated is not None:
            model = zoo.fit_quietly(calibrated, X, y)
        return model, info

    # -- input -----------------------------------------------------------------------------------
    def _check_fitted(self):
        if not hasattr(self, 'models_'):
            raise InputError('GraspSuccessPredictor is not fitted: call fit(table) or load a model')

    def table_matrix(self, table: pd.DataFrame) -> np.ndarray:
        """(n, d) float feature matrix of a try table, by the model's source."""
        self._check_fitted()
        return datasets.feature_matrix(table, self.features_, self.source)

    def as_matrix(self, X: Any) -> np.ndarray:
        """Coerce grasps to the model's (n, d) float input.

        ``X`` may be a (n, d) or (d,) array in :attr:`features_` order; a DataFrame or one of its
        rows (a Series) with columns named like the features (``cand_<metric>`` columns are
        preferred when ``source='candidate'``); one dict of name -> value (e.g.
        ``MetricResult.raw`` plus context) or a list of such dicts. Missing features raise
        InputError; NaN values are allowed (imputed).
        """
        self._check_fitted()
        d = len(self.features_)
        if isinstance(X, pd.Series):  # one row of a try table
            X = X.to_frame().T
        if isinstance(X, dict):
            X = [X]
        if isinstance(X, pd.DataFrame):
            X = datasets.with_candidate_force_closure(X)
            columns = {}
            for name in self.features_:
                # a try table has both: a candidate-metric model must read cand_*
                candidate = f'cand_{name}'
                if self.source == 'candidate' and candidate in X.columns:
                    columns[name] = X[candidate]
                elif name in X.columns:
                    columns[name] = X[name]
                elif candidate in X.columns:
                    columns[name] = X[candidate]
                else:
                    raise InputError(f'input has no column {name}')
            return pd.DataFrame(columns).apply(pd.to_numeric, errors='coerce').to_numpy(float)
        if isinstance(X, (list, tuple)) and X and isinstance(X[0], dict):
            rows = []
            for row in X:
                missing = [n for n in self.features_ if n not in row]
                if missing:
                    raise InputError(f'grasp is missing the features {", ".join(missing)}')
                rows.append([np.nan if row[n] is None else row[n] for n in self.features_])
            X = rows
        try:
            X = np.asarray(X, dtype=float)
        except (TypeError, ValueError):
            raise InputError('grasp features must be numbers') from None
        if X.ndim == 1:
            X = X[None, :]
        if X.ndim != 2 or X.shape[1] != d:
            raise InputError(f'expected (n, {d}) features {", ".join(self.features_)}, '
                             f'got shape {X.shape}')
        if np.isinf(X).any():
            raise InputError('grasp features must be finite or NaN')
        return X

    # -- prediction ------------------------------------------------------------------------------
    def _positive(self, task, X):
        model = self.models_[task]
        proba = model.predict_proba(X)
        classes = list(model.classes_)
        return proba[:, classes.index(1)] if 1 in classes else np.zeros(len(X))

    def predict_ranking_score(self, X: Any) -> np.ndarray:
        """(n,) float, the binary model's own (uncalibrated) probability of success: the order
        the calibration keeps, without the ties an isotonic calibration's steps make. Sorting
        by calibrated probability and then by this leaves no tie between distinct grasps that
        the model tells apart."""
        X = self.as_matrix(X)
        model = self.models_['binary']
        inner = getattr(model, 'calibrated_classifiers_', None)
        if not inner:
            return self._positive('binary', X)
        scores = []
        for calibrated in inner:
            base = calibrated.estimator
            classes = list(base.classes_)
            proba = base.predict_proba(X)
            scores.append(proba[:, classes.index(1)] if 1 in classes else np.zeros(len(X)))
        return np.mean(scores, axis=0)

    def predict_success_proba(self, X: Any) -> np.ndarray:
        """(n,) float, calibrated probability that one try of each grasp holds."""
        return self._positive('binary', self.as_matrix(X))

    def predict_fragile_proba(self, X: Any) -> np.ndarray:
        """(n,) float, step 1: probability that the grasp is Fragile."""
        return self._positive('fragile', self.as_matrix(X))

    def predict_robust_proba(self, X: Any) -> np.ndarray:
        """(n,) float, step 2: probability of Robust given that the grasp is homogeneous."""
        return self._positive('robust', self.as_matrix(X))

    def predict_proba(self, X: Any, mode: str = 'two_step') -> np.ndarray:
        """(n, 3) float class probabilities in ``CLASSES`` order (ROBUST, FRAGILE, FUTILE); rows
        sum to 1. ``mode='two_step'`` (thesis 5.6.4) or ``'direct'`` (the 3-class model)."""
        X = self.as_matrix(X)
        if mode == 'two_step':
            p1 = self._positive('fragile', X)
            p2 = self._positive('robust', X)
            return np.column_stack([(1 - p1) * p2, p1, (1 - p1) * (1 - p2)])
        if mode == 'direct':
            model = self.models_['three']
            proba = model.predict_proba(X)
            out = np.zeros((len(X), len(CLASSES)))
            for j, c in enumerate(model.classes_):
                out[:, CLASSES.index(c)] = proba[:, j]
            return out
        raise InputError(f"mode must be 'two_step' or 'direct', got {mode!r}")

    def predict(self, X: Any, mode: str = 'two_step') -> np.ndarray:
        """(n,) str, the most probable class of each grasp (ROBUST, FRAGILE or FUTILE)."""
        proba = self.predict_proba(X, mode)
        return np.asarray(CLASSES, dtype=object)[np.argmax(proba, axis=1)]

    def predict_grasps(self, X: Any, mode: str = 'two_step') -> list[dict[str, Any]]:
        """Per grasp: dict ``label``, ``probabilities`` (class -> p), ``success_probability``
        and ``ranking_score`` (:meth:`predict_ranking_score`)."""
        X = self.as_matrix(X)
        proba = self.predict_proba(X, mode)
        success = self.predict_success_proba(X)
        score = self.predict_ranking_score(X)
        return [{'label': CLASSES[int(np.argmax(p))],
                 'probabilities': {c: float(v) for c, v in zip(CLASSES, p)},
                 'success_probability': float(s), 'ranking_score': float(r)}
                for p, s, r in zip(proba, success, score)]

    def score_table(self, table: pd.DataFrame) -> dict[str, Any]:
        """The ``graspq score`` document on a try table (:func:`evaluation.score_predictor`)."""
        self._check_fitted()
        return evaluation.score_predictor(self, table)

    def is_fragile(self, X):
        """(n,) bool, step-1 answer."""
        return self.predict_fragile_proba(X) >= 0.5

