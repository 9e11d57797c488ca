"""How well an ordering of candidates finds the ones that hold: grouped CV on executed tries.

A **case** is what one ranking orders: the candidates of one object, hand, resting pose and
weight. A **cluster** is one candidate in a case, with its executed tries; its success rate is the
share of its valid tries that held. An ordering of a case is scored by

* ``top1``: the success rate of the cluster it puts first,
* ``top5``: the mean success rate of its first five,

and, over all tries, the AUC, the binary accuracy at 0.5 and the expected calibration error
(ECE, 10 equal-width bins) of the probabilities it gives. ``random`` is the mean success rate of
a case's clusters and ``ceiling`` the best one.

:func:`compare` scores orderings by grouped cross-validation over objects: every model is fitted
on the folds' training objects and orders the held-out objects' cases; single metrics, the mean
normalised metric, random and the ceiling need no fitting. Models:

* the zoo's classifiers (the thesis's seven, ``hgb``, ``hgb_monotone``: a per-try success
  classifier whose probability orders the candidates);
* ``lambdarank``: LightGBM's LGBMRanker (listwise LambdaRank, groups = cases, relevance = the
  cluster's success rate in quarters), a ranking objective rather than a per-try one; its scores
  are ordered, not calibrated.
"""

from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
from sklearn.metrics import roc_auc_score

from graspq_core.constants import METRIC_NAMES, SUCCESS
from graspq_core.errors import InputError
from graspq_core.learning import datasets, zoo
from graspq_core.learning.evaluation import expected_calibration_error
from graspq_core.metrics.normalization import Normalizer

#: what identifies a case: the candidates one ranking orders
CASE = ('object_id', 'hand', 'orientation_id', 'variant')
#: the success rate in quarters: LambdaRank's integer relevance
RELEVANCE_LEVELS = 4


def clusters_of(table):
    """One row per cluster of a try table: its case, its candidate's features (first try's) and
    its success rate over valid tries.

    Returns
    -------
    DataFrame with the try table's columns of the first try, ``success_rate``, ``n_tries`` and
    ``case`` (a string key)
    """
    table = datasets.prepare(table)
    table = table.assign(held=(table['score'] == SUCCESS).astype(float))
    first = table.groupby('cluster_id', sort=True).head(1).set_index('cluster_id')
    rates = table.groupby('cluster_id')['held'].agg(['mean', 'size'])
    out = first.join(rates).rename(columns={'mean': 'success_rate', 'size': 'n_tries'})
    out['case'] = out[list(CASE)].astype(str).agg('|'.join, axis=1)
    return out.reset_index()


def score_orderings(clusters, scores):
    """``top1`` / ``top5`` of an ordering, mean over cases with at least two clusters.

    Parameters
    ----------
    clusters : DataFrame from :func:`clusters_of` (``case``, ``success_rate``)
    scores : (n,) float, higher first; NaN orders last

    Returns
    -------
    dict: top1, top5, cases
    """
    s = np.nan_to_num(np.asarray(scores, float), nan=-np.inf)
    top1, top5 = [], []
    for _, rows in clusters.assign(score=s).groupby('case'):
        if len(rows) < 2:
            continue
        # ties are broken against the ordering: a score that ties gains nothing from it
        ordered = rows.sort_values(['score', 'success_rate'], ascending=[False, True])
        rates = ordered['success_rate'].to_numpy()
        top1.append(rates[0])
        top5.append(rates[:5].mean())
    return {'top1': float(np.mean(top1)) if top1 else float('nan'),
            'top5': float(np.mean(top5)) if top5 else float('nan'), 'cases': len(top1)}


def reliability(y, p, bins=10):
    """(mean predicted, observed rate, count) per equal-width bin of ``p``: the reliability
    diagram's points."""
    y, p = np.asarray(y, float), np.asarray(p, float)
    edges = np.linspace(0.0, 1.0, bins + 1)
    index = np.clip(np.digitize(p, edges[1:-1]), 0, bins - 1)
    out = []
    for b in range(bins):
        mask = index == b
        if mask.any():
            out.append((float(p[mask].mean()), float(y[mask].mean()), int(mask.sum())))
    return out


def _object_folds(table, n_splits, seed):
    objects = np.array(sorted(table['object_id'].unique()))
    rng = np.random.default_rng(seed)
    rng.shuffle(objects)
    groups = np.array_split(objects, min(n_splits, len(objects)))
    return [np.asarray(g) for g in groups if len(g)]


def _lambdarank(train_clusters, X_train, seed):
    import lightgbm
    order = np.argsort(train_clusters['case'].to_numpy(), kind='stable')
    cases = train_clusters['case'].to_numpy()[order]
    _, sizes = np.unique(cases, return_counts=True)
    relevance = np.round(train_clusters['success_rate'].to_numpy()[order]
                         * (RELEVANCE_LEVELS - 1)).astype(int)
    model = lightgbm.LGBMRanker(objective='lambdarank', n_estimators=300, learning_rate=0.05,
                                num_leaves=15, min_child_samples=20, reg_lambda=1.0,
                                random_state=seed, n_jobs=1, verbose=-1)
    model.fit(X_train[order], relevance, group=sizes)
    return model


def compare(table: pd.DataFrame, models: Sequence[str] = ('hgb', 'hgb_monotone', 'logreg',
                                                           'knn', 'tree', 'mlp', 'lambdarank'),
            features='QFOGC', n_splits=5, seed=0,
            progress: Callable[[str], object] | None = None) -> dict:
    """Score every ordering by grouped CV over objects (see the module docstring).

    Parameters
    ----------
    table : try table (``cand_*`` columns: the candidates' static closures)
    models : zoo classifier names and/or ``'lambdarank'``
    features : signal name or column names, read from the candidate (``source='candidate'``)
    n_splits : int, object folds
    seed : int

    Returns
    -------
    dict: ``orderings`` (name -> top1, top5, cases, and for probability models auc, accuracy,
    ece), ``folds`` (the held-out objects of each fold), ``n_tries``, ``n_clusters``
    """
    for name in models:
        if name != 'lambdarank' and name not in zoo.CLASSIFIERS:
            raise InputError(f'unknown model {name!r} (zoo classifiers or lambdarank)')
    tries = datasets.prepare(table)
    clusters = clusters_of(tries)
    names = tuple(datasets.feature_names(features))
    X_tries = datasets.feature_matrix(tries, names, 'candidate')
    X_clusters = datasets.feature_matrix(clusters, names, 'candidate')
    y_tries = (tries['score'] == SUCCESS).to_numpy(int)
    folds = _object_folds(clusters, n_splits, seed)
    out_scores = {name: np.full(len(clusters), np.nan) for name in models}
    out_tries = {name: np.full(len(tries), np.nan) for name in models if name != 'lambdarank'}
    for k, held in enumerate(folds):
        test_c = clusters['object_id'].isin(held).to_numpy()
        test_t = tries['object_id'].isin(held).to_numpy()
        for name in models:
            if progress:
                progress(f'fold {k + 1}/{len(folds)}: {name}')
            if name == 'lambdarank':
                model = _lambdarank(clusters[~test_c], X_clusters[~test_c], seed)
                out_scores[name][test_c] = model.predict(X_clusters[test_c])
                continue
            model = zoo.fit_quietly(zoo.make_classifier(name, seed, names), X_tries[~test_t],
                                    y_tries[~test_t])
            classes = list(model.classes_)
            positive = classes.index(1) if 1 in classes else None

            def proba(X, model=model, positive=positive):
                return model.predict_proba(X)[:, positive] if positive is not None \
                    else np.zeros(len(X))
            out_scores[name][test_c] = proba(X_clusters[test_c])
            out_tries[name][test_t] = proba(X_tries[test_t])
    orderings = {}
    for name in models:
        row = score_orderings(clusters, out_scores[name])
        if name in out_tries:
            p = out_tries[name]
            row.update(auc=float(roc_auc_score(y_tries, p)) if len(np.unique(y_tries)) > 1
                       else float('nan'),
                       accuracy=float(np.mean((p >= 0.5) == y_tries)),
                       ece=expected_calibration_error(y_tries, p))
        orderings[name] = row
    cand = datasets.with_candidate_force_closure(clusters)
    for metric in METRIC_NAMES:
        orderings[metric] = score_orderings(clusters, cand[f'cand_{metric}'].to_numpy(float))
    # the mean of the ten metrics normalised by the thesis's P10 / P90 (Table 4.14)
    raw = cand[[f'cand_{m}' for m in METRIC_NAMES]].astype(float).to_numpy()
    normalised = Normalizer.default().transform(raw)
    with np.errstate(all='ignore'):
        orderings['mean_normalised'] = score_orderings(clusters, np.nanmean(normalised, axis=1))
    rates = clusters.groupby('case')['success_rate']
    multi = rates.size() >= 2
    orderings['random'] = {'top1': float(rates.mean()[multi].mean()),
                           'top5': float(rates.mean()[multi].mean()), 'cases': int(multi.sum())}
    orderings['ceiling'] = score_orderings(clusters, clusters['success_rate'].to_numpy())
    return {'orderings': orderings, 'folds': [sorted(map(str, f)) for f in folds],
            'n_tries': int(len(tries)), 'n_clusters': int(len(clusters)),
            'features': list(names)}
