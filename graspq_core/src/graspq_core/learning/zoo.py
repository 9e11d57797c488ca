"""The seven classifiers of thesis 5.3 as scikit-learn pipelines, and their hyper-parameter search.

Every pipeline is ``impute (median) -> standardise -> classifier``: metrics can be NaN (undefined
for a grasp) and live on very different scales (QA2 up to hundreds, QC1 below 0.3). Default
parameters are the thesis's choices; :func:`param_grid` starts from them.

=============  ==========================================================================
name           classifier (thesis 5.3 setting)
=============  ==========================================================================
logreg         logistic regression, L1, C = 1 (saga solver)
naive_bayes    Gaussian naive Bayes
knn            k-nearest neighbours, k = 5, distance weights (k searched 1-20)
tree           decision tree, Gini, max depth 5
svm            RBF SVM; probabilities by sigmoid calibration (3-fold)
gp             Gaussian process classifier, squared-exponential kernel, marginal likelihood
mlp            multi-layer perceptron, 17 hidden units, L2-regularised, early stopping
hgb            gradient-boosted trees (scikit-learn's HistGradientBoostingClassifier; not
               one of the thesis's): handles NaN itself, continuous scores
hgb_monotone   the same, with monotone constraints where the physics says more is never
               worse: QC1, QC2 (the wrench-space margins) and force closure rising
=============  ==========================================================================

The GP costs O(n^3) in the training tries; above :data:`GP_MAX_TRAIN` tries it is fitted on a
stratified random subset (said in its ``subsample_`` attribute), so that it stays usable.
"""

import warnings

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.calibration import CalibratedClassifierCV
from sklearn.ensemble import HistGradientBoostingClassifier
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessClassifier
from sklearn.gaussian_process.kernels import RBF, ConstantKernel
from sklearn.impute import SimpleImputer
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import GridSearchCV
from sklearn.naive_bayes import GaussianNB
from sklearn.neighbors import KNeighborsClassifier
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from sklearn.tree import DecisionTreeClassifier

from graspq_core.errors import InputError

CLASSIFIERS = ('logreg', 'naive_bayes', 'knn', 'tree', 'svm', 'gp', 'mlp', 'hgb',
               'hgb_monotone')
#: features whose larger values never make a grasp less likely to hold (hgb_monotone)
MONOTONE_RISING = ('QC1', 'QC2', 'force_closure')
GP_MAX_TRAIN = 800


class SubsampledGP(ClassifierMixin, BaseEstimator):
    """GaussianProcessClassifier fitted on at most ``max_train`` stratified random rows."""

    def __init__(self, max_train=GP_MAX_TRAIN, random_state=0):
        self.max_train = max_train
        self.random_state = random_state

    def fit(self, X, y):
        X = np.asarray(X, dtype=float)
        y = np.asarray(y)
        rows = np.arange(len(y))
        if len(y) > self.max_train:
            rng = np.random.default_rng(self.random_state)
            rows = np.sort(rng.choice(len(y), self.max_train, replace=False))
        self.subsample_ = int(len(rows))
        kernel = ConstantKernel(1.0, (1e-2, 1e2)) * RBF(1.0, (1e-2, 1e2))
        self.gp_ = GaussianProcessClassifier(kernel=kernel, random_state=self.random_state)
        self.gp_.fit(X[rows], y[rows])
        self.classes_ = self.gp_.classes_
        return self

    def predict(self, X):
        return self.gp_.predict(X)

    def predict_proba(self, X):
        return self.gp_.predict_proba(X)


def _estimator(name, seed):
    if name == 'logreg':
        return LogisticRegression(l1_ratio=1.0, C=1.0, solver='saga', max_iter=5000,
                                  random_state=seed)
    if name == 'naive_bayes':
        return GaussianNB()
    if name == 'knn':
        return KNeighborsClassifier(n_neighbors=5, weights='distance')
    if name == 'tree':
        return DecisionTreeClassifier(criterion='gini', max_depth=5, random_state=seed)
    if name == 'svm':
        return CalibratedClassifierCV(SVC(kernel='rbf', C=1.0, gamma='scale',
                                          random_state=seed), method='sigmoid', cv=3)
    if name == 'gp':
        return SubsampledGP(random_state=seed)
    if name == 'mlp':
        return MLPClassifier(hidden_layer_sizes=(17,), alpha=1e-2, early_stopping=True,
                             max_iter=2000, random_state=seed)
    if name in ('hgb', 'hgb_monotone'):
        return HistGradientBoostingClassifier(learning_rate=0.1, max_iter=150, max_leaf_nodes=15,
                                              min_samples_leaf=40, l2_regularization=1.0,
                                              early_stopping=False, random_state=seed)
    raise InputError(f'unknown classifier {name!r}; choose from {", ".join(CLASSIFIERS)}')


def make_classifier(name, seed=0, features=()):
    """A fresh, unfitted pipeline ``impute -> scale -> <name>`` with the thesis's parameters
    (the gradient-boosted trees take NaN and any scale themselves: ``<name>`` alone; the
    monotone one needs the ``features`` names its constraints are on)."""
    if name in ('hgb', 'hgb_monotone'):
        clf = _estimator(name, seed)
        if name == 'hgb_monotone' and len(features):
            clf.set_params(monotonic_cst=[1 if f in MONOTONE_RISING else 0 for f in features])
        return Pipeline([('clf', clf)])
    return Pipeline([
        ('impute', SimpleImputer(strategy='median', keep_empty_features=True)),
        ('scale', StandardScaler()),
        ('clf', _estimator(name, seed)),
    ])


_GRIDS: dict[str, dict[str, list]] = {
    'logreg': {'clf__C': [1.0, 2.0, 0.1, 10.0], 'clf__l1_ratio': [1.0, 0.0]},
    'naive_bayes': {'clf__var_smoothing': [1e-9, 1e-6, 1e-3]},
    'knn': {'clf__n_neighbors': list(range(1, 21)), 'clf__weights': ['distance', 'uniform']},
    'tree': {'clf__max_depth': [5, 3, 4, 6, 8, 12], 'clf__criterion': ['gini', 'entropy'],
             'clf__min_samples_leaf': [1, 5, 20]},
    'svm': {'clf__estimator__C': [1.0, 0.1, 10.0, 100.0],
            'clf__estimator__gamma': ['scale', 0.01, 0.1, 1.0]},
    'gp': {},  # kernel hyper-parameters come from the marginal likelihood
    'mlp': {'clf__alpha': [1e-2, 1e-3, 1e-1, 1.0], 'clf__hidden_layer_sizes': [(17,), (32, 16)]},
    'hgb': {'clf__max_leaf_nodes': [15, 7, 31], 'clf__min_samples_leaf': [40, 100]},
    'hgb_monotone': {'clf__max_leaf_nodes': [15, 7, 31], 'clf__min_samples_leaf': [40, 100]},
}
_SMALL: dict[str, dict[str, list]] = {
    'logreg': {'clf__C': [1.0, 0.1]},
    'naive_bayes': {},
    'knn': {'clf__n_neighbors': [3, 5, 9]},
    'tree': {'clf__max_depth': [3, 5]},
    'svm': {'clf__estimator__C': [1.0, 10.0]},
    'gp': {},
    'mlp': {'clf__alpha': [1e-2, 1.0]},
    'hgb': {'clf__max_leaf_nodes': [15, 7]},
    'hgb_monotone': {'clf__max_leaf_nodes': [15, 7]},
}


def param_grid(name, size='full'):
    """Grid searched for a classifier: ``'full'`` (from the thesis values outward), ``'small'``
    (a few values, for tests and quick runs) or ``'none'`` (thesis values only)."""
    if name not in CLASSIFIERS:
        raise InputError(f'unknown classifier {name!r}; choose from {", ".join(CLASSIFIERS)}')
    if size == 'none':
        return {}
    if size not in ('full', 'small'):
        raise InputError(f"grid size must be 'full', 'small' or 'none', got {size!r}")
    return dict((_GRIDS if size == 'full' else _SMALL)[name])


def fit_quietly(estimator, X, y):
    """Fit, silencing convergence warnings (MLP early stopping and GP optimiser bounds), on one
    OpenMP thread: the gradient-boosted trees' histograms then sum in one order (the same model
    on any machine), and a busy machine's cores are not oversubscribed (their spin-waiting
    threads made a small fit 20x slower at load 8 on 2 cores)."""
    from threadpoolctl import threadpool_limits
    with warnings.catch_warnings(), threadpool_limits(limits=1, user_api='openmp'):
        warnings.simplefilter('ignore', ConvergenceWarning)
        warnings.simplefilter('ignore', UserWarning)
        return estimator.fit(X, y)


def tune(name, X, y, folds, grid='full', scoring='accuracy', seed=0, gp_max_train=None,
         features=()):
    """Search a classifier's grid by cross-validation and refit the best on all of ``X``.

    Parameters
    ----------
    name : one of :data:`CLASSIFIERS`
    X : (n, d) float; y : (n,) labels
    folds : list of (train, test) index pairs (:func:`graspq_core.learning.splits.cv_folds`)
    grid : ``'full'``, ``'small'`` or ``'none'``
    scoring : sklearn scorer name
    gp_max_train : int or None, training subsample cap of the GP (default :data:`GP_MAX_TRAIN`)
    features : the names of ``X``'s columns (for hgb_monotone's constraints)

    Returns
    -------
    estimator : fitted pipeline
    info : dict with ``cv_score`` (mean CV score of the chosen parameters; NaN when there was
      nothing to search), ``cv_std`` and ``params`` (the chosen grid values)
    """
    grid_values = param_grid(name, grid)
    pipeline = make_classifier(name, seed, features)
    if name == 'gp' and gp_max_train:
        pipeline.set_params(clf__max_train=int(gp_max_train))
    if not grid_values or not folds:
        return fit_quietly(pipeline, X, y), {'cv_score': float('nan'), 'cv_std': float('nan'),
                                              'params': {}}
    search = GridSearchCV(pipeline, grid_values, scoring=scoring, cv=folds, n_jobs=1,
                          error_score=np.nan, refit=True)
    fit_quietly(search, X, y)
    params = {k: (list(v) if isinstance(v, tuple) else v) for k, v in search.best_params_.items()}
    std = float(search.cv_results_['std_test_score'][search.best_index_])
    return search.best_estimator_, {'cv_score': float(search.best_score_), 'cv_std': std,
                                    'params': params}


def clone_classifier(estimator):
    """Unfitted copy with the same parameters."""
    return clone(estimator)
