"""``graspq bench learning``: training and prediction cost of the success predictor.

Measured on a SYNTHETIC campaign (the figures are about speed, not accuracy). Targets: a single
grasp predicted in under 5 ms and 1,000 grasps in under 0.2 s, so that the ranking service can score
a full candidate set per request; a model loads in under 2 s.
"""

import json
import os
import sys
import tempfile
import time

import numpy as np


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('fitting the predictor on a synthetic campaign, predicting one grasp and '
                 '1,000 grasps, saving and loading the model'),
    'leaves_out': ('reading try tables; accuracy (synthetic data)')}


def run(args):
    from graspq_core.learning import datasets
    from graspq_core.learning.persistence import load_model, save_model
    from graspq_core.learning.predictor import GraspSuccessPredictor
    from graspq_core.learning.synthetic import synthetic_campaign
    table = datasets.prepare(synthetic_campaign(n_objects=12, candidates_per_object=10, seed=0))
    figures = {'n_train_tries': int(len(table))}
    for name, kwargs in (('auto_small_grid', dict(classifier='auto', grid='small')),
                         ('knn_full_grid', dict(classifier='knn', grid='full'))):
        t = time.perf_counter()
        predictor = GraspSuccessPredictor(cv_split='objects', **kwargs).fit(table)
        figures[f'fit_seconds_{name}'] = time.perf_counter() - t
    X = predictor.table_matrix(table)
    one = {n: float(v) for n, v in zip(predictor.features_, X[0])}
    predictor.predict_grasps(one)
    reps = 50
    t = time.perf_counter()
    for _ in range(reps):
        predictor.predict_grasps(one)
    figures['single_grasp_ms'] = (time.perf_counter() - t) / reps * 1e3
    batch = X[np.arange(1000) % len(X)]
    t = time.perf_counter()
    predictor.predict_grasps(batch)
    figures['batch_1000_seconds'] = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, 'model')
        save_model(predictor, path)
        figures['model_bytes'] = os.path.getsize(os.path.join(path, 'model.skops'))
        t = time.perf_counter()
        load_model(path)
        figures['load_seconds'] = time.perf_counter() - t
    figures['targets_met'] = bool(figures['single_grasp_ms'] < 5
                                  and figures['batch_1000_seconds'] < 0.2
                                  and figures['load_seconds'] < 2)
    if getattr(args, 'json', False):
        print(json.dumps(figures))
    else:
        for k, v in figures.items():
            print(f'{k}: {v:.4g}' if isinstance(v, float) else f'{k}: {v}', file=sys.stdout)
    return 0
