"""Scores of success predictors and the baselines they are compared with.

Binary scores: accuracy, precision, recall, F1, ROC AUC, Brier score, expected calibration error
(ECE, 10 equal-width bins) and the null error rate (the error of always answering the majority
class, the thesis's baseline beside every accuracy).

Baselines, always chosen on the training split only:

- single-metric threshold rules (:class:`ThresholdRule`, one per metric; the best by training
  accuracy is "the best single metric"),
- the threshold rule on QC1 (epsilon, the classic Ferrari-Canny quality),
- a physics baseline when the table has a ``physics_success_rate`` column (success rate of
  perturbed dynamic simulations of the candidate, Kappler et al. 2015 style); its cost is read from
  ``physics_seconds`` when present.
"""

import math

import numpy as np
from sklearn import metrics as skm

from graspq_core.errors import InputError
from graspq_core.learning import datasets, splits, zoo
from graspq_core.constants import CLASSES, FRAGILE, METRIC_NAMES, ROBUST
from graspq_core.labels import binary_labels


def _nan_if(condition, fn):
    return float(fn()) if condition else float('nan')


def expected_calibration_error(y_true, p_success, n_bins=10):
    """ECE: share-weighted mean |observed success rate - mean predicted probability| over
    ``n_bins`` equal-width probability bins.

    Parameters
    ----------
    y_true : (n,) int in {0, 1}; p_success : (n,) float in [0, 1]
    """
    y_true = np.asarray(y_true, dtype=float)
    p = np.clip(np.asarray(p_success, dtype=float), 0.0, 1.0)
    if len(y_true) == 0:
        return float('nan')
    bins = np.minimum((p * n_bins).astype(int), n_bins - 1)
    ece = 0.0
    for b in range(n_bins):
        mask = bins == b
        if mask.any():
            ece += mask.mean() * abs(y_true[mask].mean() - p[mask].mean())
    return float(ece)


def null_error_rate(y_true):
    """Error of always predicting the most frequent class of ``y_true``."""
    y_true = np.asarray(y_true)
    if len(y_true) == 0:
        return float('nan')
    _, counts = np.unique(y_true, return_counts=True)
    return float(1.0 - counts.max() / len(y_true))


def binary_scores(y_true, p_success, threshold=0.5):
    """All binary scores of predicted success probabilities.

    Parameters
    ----------
    y_true : (n,) int in {0, 1}
    p_success : (n,) float in [0, 1], predicted probability of success
    threshold : float, predicted success when ``p_success >= threshold``

    Returns
    -------
    scores : dict n, accuracy, precision, recall, f1, auc, brier, ece, null_error_rate
      (AUC is NaN when ``y_true`` has one class only)
    """
    y_true = np.asarray(y_true, dtype=int)
    p = np.asarray(p_success, dtype=float)
    if y_true.shape != p.shape:
        raise InputError(f'y_true and p_success differ in shape: {y_true.shape} vs {p.shape}')
    y_pred = (p >= threshold).astype(int)
    both = len(np.unique(y_true)) == 2
    n = len(y_true)
    return {
        'n': int(n),
        'accuracy': _nan_if(n, lambda: skm.accuracy_score(y_true, y_pred)),
        'precision': _nan_if(n, lambda: skm.precision_score(y_true, y_pred, zero_division=0)),
        'recall': _nan_if(n, lambda: skm.recall_score(y_true, y_pred, zero_division=0)),
        'f1': _nan_if(n, lambda: skm.f1_score(y_true, y_pred, zero_division=0)),
        'auc': _nan_if(both, lambda: skm.roc_auc_score(y_true, p)),
        'brier': _nan_if(n, lambda: skm.brier_score_loss(y_true, p, pos_label=1)
                         if both else np.mean((p - y_true) ** 2)),
        'ece': expected_calibration_error(y_true, p),
        'null_error_rate': null_error_rate(y_true),
    }


def label_scores(y_true, y_pred, labels=CLASSES):
    """Accuracy, macro F1, null error rate and confusion matrix (rows true, columns predicted,
    in ``labels`` order) of class labels."""
    y_true = np.asarray(y_true, dtype=object)
    y_pred = np.asarray(y_pred, dtype=object)
    n = len(y_true)
    return {
        'n': int(n),
        'accuracy': _nan_if(n, lambda: np.mean(y_true == y_pred)),
        'f1_macro': _nan_if(n, lambda: skm.f1_score(y_true, y_pred, labels=list(labels),
                                                    average='macro', zero_division=0)),
        'null_error_rate': null_error_rate(y_true),
        'labels': list(labels),
        'confusion': skm.confusion_matrix(y_true, y_pred, labels=list(labels)).tolist()
        if n else [],
    }


class ThresholdRule:
    """Predict success from one value by a threshold and a direction chosen on training data.

    ``direction`` +1 predicts success for ``x >= threshold``, -1 for ``x <= threshold``. NaN
    values get the training majority class.
    """

    def __init__(self, name=''):
        self.name = name

    def fit(self, x, y):
        """x : (n,) float; y : (n,) int in {0, 1}. Maximises training accuracy."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=int)
        self.majority_ = int(np.mean(y) >= 0.5) if len(y) else 0
        ok = np.isfinite(x)
        xs, ys = x[ok], y[ok]
        best = (-1.0, math.inf, 1)
        if len(xs):
            order = np.argsort(xs)
            xs, ys = xs[order], ys[order]
            # predicted success for the top (n - i) values when direction = +1
            ones_above = np.concatenate([np.cumsum(ys[::-1])[::-1], [0]])
            zeros_below = np.concatenate([[0], np.cumsum(1 - ys)])
            acc_up = (ones_above + zeros_below) / len(ys)
            acc_down = 1.0 - acc_up
            cuts = np.concatenate([[xs[0] - 1.0], (xs[:-1] + xs[1:]) / 2, [xs[-1] + 1.0]])
            for acc, direction in ((acc_up, 1), (acc_down, -1)):
                i = int(np.argmax(acc))
                if acc[i] > best[0]:
                    best = (float(acc[i]), float(cuts[i]), direction)
        self.threshold_ = best[1]
        self.direction_ = best[2]
        self.train_accuracy_ = float(np.mean(self.predict(x) == y)) if len(y) else float('nan')
        return self

    def predict(self, x):
        """(n,) int in {0, 1}."""
        x = np.asarray(x, dtype=float)
        out = np.full(len(x), self.majority_, dtype=int)
        ok = np.isfinite(x)
        if self.direction_ > 0:
            out[ok] = (x[ok] >= self.threshold_).astype(int)
        else:
            out[ok] = (x[ok] <= self.threshold_).astype(int)
        return out

    def to_dict(self):
        return {'name': self.name, 'threshold': self.threshold_, 'direction': self.direction_,
                'majority': self.majority_, 'train_accuracy': self.train_accuracy_}

    @classmethod
    def from_dict(cls, d):
        try:
            rule = cls(str(d['name']))
            rule.threshold_ = float(d['threshold'])
            rule.direction_ = 1 if int(d['direction']) > 0 else -1
            rule.majority_ = int(d['majority'])
            rule.train_accuracy_ = float(d['train_accuracy'])
        except (KeyError, TypeError, ValueError):
            raise InputError('threshold rule entry is malformed') from None
        return rule


def fit_single_metric_rules(table, source='try', metrics=METRIC_NAMES):
    """One :class:`ThresholdRule` per metric column present in ``table``, fitted on its success.

    Returns
    -------
    rules : dict metric name -> fitted ThresholdRule
    """
    y = binary_labels(table['score'])
    rules = {}
    for name in metrics:
        column = f'cand_{name}' if source == 'candidate' else name
        if column in table.columns:
            x = np.asarray(table[column], dtype=float)
            rules[name] = ThresholdRule(name).fit(x, y)
    return rules


def best_rule(rules):
    """Name of the rule with the best training accuracy."""
    if not rules:
        raise InputError('no metric columns to build single-metric baselines from')
    return max(rules, key=lambda k: rules[k].train_accuracy_)


def rule_scores(rules, table, source='try'):
    """Accuracy of every rule on ``table``: dict name -> accuracy."""
    y = binary_labels(table['score'])
    out = {}
    for name, rule in rules.items():
        column = f'cand_{name}' if source == 'candidate' else name
        if column in table.columns:
            out[name] = float(np.mean(rule.predict(np.asarray(table[column], float)) == y))
    return out


def physics_baseline(table):
    """Scores of the ``physics_success_rate`` column as a success probability, or None when the
    table has no such column (or it is all NaN). Adds ``seconds_per_candidate`` when the table has
    ``physics_seconds``."""
    if 'physics_success_rate' not in table.columns:
        return None
    p = np.asarray(table['physics_success_rate'], dtype=float)
    ok = np.isfinite(p)
    if not ok.any():
        return None
    y = binary_labels(table['score'])
    scores = binary_scores(y[ok], p[ok])
    scores['coverage'] = float(ok.mean())
    if 'physics_seconds' in table.columns:
        per_candidate = table.groupby('candidate_id')['physics_seconds'].first()
        scores['seconds_per_candidate'] = float(np.nanmean(per_candidate.to_numpy(float)))
    return scores


def score_predictor(predictor, table):
    """The ``graspq score`` document of a fitted predictor on a try table (no refitting).

    Returns
    -------
    doc : dict with n, binary (all :func:`binary_scores`), three_class, direct_three_class,
      fragile_filter, robust_vs_futile (:func:`label_scores`-style dicts), best_single_metric
      (the rule best on the predictor's training data, scored here), qc1_threshold, physics
    """
    table = datasets.prepare(table)
    X = predictor.table_matrix(table)
    y = binary_labels(table['score'])
    truth = table['group_label' if predictor.label_by == 'group_id' else 'cluster_label']
    truth = truth.to_numpy(dtype=object)
    p_success = predictor.predict_success_proba(X)
    proba = predictor.predict_proba(X)
    pred = np.asarray(CLASSES, dtype=object)[np.argmax(proba, axis=1)]
    direct = predictor.predict(X, mode='direct')
    fragile_true = truth == FRAGILE
    fragile_pred = predictor.predict_fragile_proba(X) >= 0.5
    homogeneous = ~fragile_true
    robust_pred = predictor.predict_robust_proba(X[homogeneous]) >= 0.5
    robust_true = truth[homogeneous] == ROBUST
    doc = {
        'n': int(len(table)),
        'binary': binary_scores(y, p_success),
        'three_class': label_scores(truth, pred),
        'direct_three_class': label_scores(truth, direct),
        'fragile_filter': {
            'n': int(len(truth)),
            'accuracy': float(np.mean(fragile_pred == fragile_true)),
            'null_error_rate': null_error_rate(fragile_true)},
        'robust_vs_futile': {
            'n': int(homogeneous.sum()),
            'accuracy': _nan_if(homogeneous.any(), lambda: np.mean(robust_pred == robust_true)),
            'null_error_rate': null_error_rate(robust_true)},
    }
    rules = predictor.single_metric_rules_
    accuracies = rule_scores(rules, table, predictor.source)
    best = predictor.best_single_metric_
    doc['best_single_metric'] = {'name': best, 'accuracy': accuracies.get(best, float('nan')),
                                 'threshold': rules[best].threshold_,
                                 'direction': rules[best].direction_}
    doc['single_metrics'] = accuracies
    doc['qc1_threshold'] = {'accuracy': accuracies.get('QC1', float('nan'))}
    doc['physics'] = physics_baseline(table)
    # the ranking view: how the model orders the candidates of each case (ranking_eval)
    from graspq_core.learning.ranking_eval import clusters_of, reliability, score_orderings
    doc['reliability'] = reliability(y, p_success)
    clusters = clusters_of(table)
    try:
        scores = predictor.predict_success_proba(predictor.table_matrix(clusters))
        ties = predictor.predict_ranking_score(predictor.table_matrix(clusters))
        doc['ranking'] = score_orderings(clusters, scores + 1e-9 * ties)
        doc['ranking']['ceiling'] = score_orderings(clusters, clusters['success_rate'])['top1']
        rates = clusters.groupby('case')['success_rate']
        multi = rates.size() >= 2
        doc['ranking']['random'] = float(rates.mean()[multi].mean())
        doc['ranking']['distinct_scores'] = int(len(np.unique(np.round(scores, 12))))
    except InputError:
        pass
    return doc


def compare_classifiers(table, how='objects', features='QM', source='try', target='binary',
                        classifiers=zoo.CLASSIFIERS, grid='full', n_splits=10, test_size=0.2,
                        seed=0, progress=None, gp_max_train=None):
    """Thesis-style comparison: each classifier tuned by grouped CV on the training split
    (``n_splits`` folds), then scored on the held-out test split.

    Parameters
    ----------
    table : try table (or a view)
    how : split (:data:`graspq_core.learning.splits.SPLITS`)
    target : ``'binary'`` (success), ``'fragile'`` (Fragile vs homogeneous), ``'robust'``
      (Robust vs Futile on homogeneous groups) or ``'three'`` (3-class)
    progress : callable(name) or None, called before each classifier
    gp_max_train : int or None, cap on the GP's training subsample (its cost is O(n^3))

    Returns
    -------
    rows : list of dict classifier, cv_accuracy, cv_std, test (scores), params
    """
    table = datasets.prepare(table)
    y_all, keep = target_labels(table, target)
    table, y_all = table[keep].reset_index(drop=True), y_all[keep]
    train, test = splits.train_test_indices(table, how, test_size, seed)
    X = datasets.feature_matrix(table, features, source)
    folds = splits.check_folds_have_classes(
        splits.cv_folds(table.iloc[train], how, n_splits, seed, y=y_all[train]), y_all[train])
    rows = []
    for name in classifiers:
        if progress:
            progress(name)
        model, info = zoo.tune(name, X[train], y_all[train], folds, grid, seed=seed,
                               gp_max_train=gp_max_train,
                               features=datasets.feature_names(features))
        if not np.isfinite(info['cv_score']) and folds:
            cv = [np.mean(zoo.fit_quietly(zoo.clone_classifier(model), X[train][tr],
                                          y_all[train][tr]).predict(X[train][te])
                          == y_all[train][te]) for tr, te in folds]
            info['cv_score'], info['cv_std'] = float(np.mean(cv)), float(np.std(cv))
        pred = model.predict(X[test])
        if target == 'three':
            test_scores = label_scores(y_all[test], pred)
        else:
            proba = model.predict_proba(X[test])[:, list(model.classes_).index(1)] \
                if 1 in model.classes_ else np.zeros(len(test))
            test_scores = binary_scores(y_all[test], proba)
        rows.append({'classifier': name, 'cv_accuracy': info['cv_score'],
                     'cv_std': info['cv_std'], 'test': test_scores, 'params': info['params'],
                     'n_train': int(len(train)), 'n_test': int(len(test))})
    return rows


def target_labels(table, target, label_by='group_id'):
    """Labels of a learning task and the rows that take part in it.

    Returns
    -------
    y : (n,) int (binary tasks) or object (``'three'``); keep : (n,) bool
    """
    labels = table['group_label' if label_by == 'group_id' else 'cluster_label']
    labels = labels.to_numpy(dtype=object)
    keep = np.ones(len(table), dtype=bool)
    if target == 'binary':
        return binary_labels(table['score']), keep
    if target == 'fragile':
        return (labels == FRAGILE).astype(int), keep
    if target == 'robust':
        return (labels == ROBUST).astype(int), labels != FRAGILE
    if target == 'three':
        return labels, keep
    raise InputError(f"target must be 'binary', 'fragile', 'robust' or 'three', got {target!r}")
