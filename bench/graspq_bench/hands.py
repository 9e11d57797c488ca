"""``graspq bench hands``: speed of the hand benchmark, extrapolated to a thesis-sized run.

Runs :func:`graspq_core.analysis.hand_benchmark.benchmark_hands` on three hands x one object with a
small success model trained on SYNTHETIC data (only the timing matters here), once without and
once with sensitivity, on all cores, and extrapolates linearly to the thesis's size: 1,000
candidates x 20 objects x 3 hands, plus GSI_N from 20 references x 50 variations per hand and
object (thesis 6.2; closures counted include references that failed force closure, with
``cores`` workers). The extrapolation ignores pool start-up (a few seconds per hand and object,
which a large run amortises) and object-to-object differences in closing time.
"""

import json
import os
import tempfile
import time

HANDS = ('barrett', 'sdh', 'sah')
THESIS = {'candidates': 1000, 'objects': 20, 'hands': 3, 'references': 20, 'variations': 50}


def _model(directory):
    from graspq_core.learning import GraspSuccessPredictor, save_model
    from graspq_core.learning.synthetic import synthetic_campaign
    table = synthetic_campaign(n_objects=3, candidates_per_object=8, seed=0)
    predictor = GraspSuccessPredictor(classifier='logreg', grid='none', n_splits=3).fit(table)
    save_model(predictor, directory)
    return directory


def run(args):
    from graspq_core.analysis.hand_benchmark import benchmark_hands
    candidates = int(max(20, min(400, (args.seconds or 60.0) * 2)))
    with tempfile.TemporaryDirectory() as tmp:
        model = _model(f'{tmp}/model')
        start = time.perf_counter()
        plain = benchmark_hands(HANDS, ['bottle'], f'{tmp}/a', candidates=candidates, model=model,
                                sensitivity_references=0, progress=False)
        closing_s = time.perf_counter() - start
        refs, variations = 2, 20
        start = time.perf_counter()
        sens = benchmark_hands(HANDS, ['bottle'], f'{tmp}/a', candidates=candidates, model=model,
                               sensitivity_references=refs, sensitivity_variations=variations,
                               progress=False)
        # the tables exist now, so the second run's time is the sensitivity (+ reading)
        sensitivity_s = time.perf_counter() - start
    n = float(plain.summary['candidates'].sum())
    per_candidate = closing_s / n
    # one process (few closures per hand and object); a thesis-sized run uses the pool
    per_closure = sensitivity_s / max(sens.settings['sensitivity_closures'], 1)
    cores = os.cpu_count() or 1
    thesis_candidates = THESIS['candidates'] * THESIS['objects'] * THESIS['hands']
    thesis_closures = (THESIS['hands'] * THESIS['objects'] * THESIS['references']
                       * (THESIS['variations'] + 1))
    figures = {'candidates_timed': int(n), 'hands': list(HANDS), 'object': 'bottle',
               'candidate_s': per_candidate, 'sensitivity_closure_s': per_closure,
               'thesis_tables_h': thesis_candidates * per_candidate / 3600,
               'sensitivity_closures': sens.settings['sensitivity_closures'], 'cores': cores,
               'thesis_sensitivity_h_one_process': thesis_closures * per_closure / 3600,
               # not measured on `cores` cores: the one-process figure divided by them
               'thesis_sensitivity_h_projected': thesis_closures * per_closure / cores / 3600,
               'default_sensitivity_h': (THESIS['hands'] * THESIS['objects'] * refs
                                         * (variations + 1) * per_closure / 3600)}
    figures.update({
        'load_average_1min': os.getloadavg()[0],
        'includes': 'tables: benchmark_hands on all cores, pool start-up, closures, metrics, '
                    'predictions and report of 3 hands x the bottle (wall time / candidates); '
                    'sensitivity: measured in one process',
        'leaves_out': 'object-to-object differences (one object); the sensitivity on several '
                      'cores is projected (one-process time / cores, linear scaling assumed), '
                      'not measured; the success model is a stand-in trained on synthetic data'})
    if args.json:
        print(json.dumps(figures))
    else:
        print(f'{int(n)} candidates ({", ".join(HANDS)} on the bottle, all cores): '
              f'{1e3 * per_candidate:.1f} ms per candidate incl. pool start-up; sensitivity '
              f'{1e3 * per_closure:.1f} ms per closure in one process '
              f'({figures["sensitivity_closures"]} closures)')
        print(f'thesis-sized run (1000 candidates x 20 objects x 3 hands), extrapolated '
              f'linearly: tables {figures["thesis_tables_h"]:.2f} h on {cores} cores; GSI_N '
              f'with 20 x 50 variations {figures["thesis_sensitivity_h_one_process"]:.2f} h in '
              f'one process (projected to {cores} cores, not measured: '
              f'{figures["thesis_sensitivity_h_projected"]:.2f} h); default 2 x 20, one '
              f'process: {figures["default_sensitivity_h"]:.2f} h')
        print(f'1-min load {figures["load_average_1min"]:.1f}; includes: {figures["includes"]}; '
              f'leaves out: {figures["leaves_out"]}')
    return 0
