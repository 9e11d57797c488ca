"""Hand benchmark: compare hands by metric statistics, sensitivity, feasibility and predicted
Robust / Fragile / Futile shares (thesis 6.2 Tables 6.1-6.8, 6.4 Table 6.14 and Fig. 6.6).

Per hand and object, :func:`graspq_core.candidate_table.generate_table` generates and closes the
candidates (all cores, resumable tables under ``OUT/tables/<hand>/<object>/candidates.csv``).
Per hand:

* feasibility: candidates generated, in collision, without contact, *with contact* (a grasp, the
  thesis's "generated grasps") and in force closure;
* statistics of the seven independent metrics over the grasps with contact (Tables 6.1-6.7);
* GSI_N per metric (Table 6.8) from ``sensitivity_references`` random references per object, each
  with ``sensitivity_variations`` pose variations (:func:`graspq_core.analysis.run_sensitivity`;
  the thesis used 20 references x 50 variations);
* the predictor's class of every grasp with contact (two-step model, thesis 5.6.4), and the shares
  of Robust, Fragile and Futile (Table 6.14). The candidate's metrics are the input; object
  features are the object's volume and mass, the gravity vector the canonical (0, 0, -1).
"""

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from graspq_core.constants import CLOSURE_FEATURES, CLASSES as CLASS_NAMES
from graspq_core.constants import INDEPENDENT_METRICS, METRIC_NAMES
from graspq_core.errors import InputError

COUNT_COLUMNS = ('candidates', 'in_collision', 'no_contact', 'with_contact', 'force_closure')


@dataclass
class BenchmarkResult:
    """Everything :func:`benchmark_hands` measured.

    Attributes
    ----------
    summary : pandas.DataFrame, one row per hand: counts, class shares, mean GSI_N, seconds
    grasps : pandas.DataFrame, one row per candidate with contact: hand, object_id, metrics,
        predicted class and class probabilities
    statistics : dict metric -> pandas.DataFrame (index hand), like Tables 6.1-6.7
    gsi_n : pandas.DataFrame, (hands, metrics) percent, like Table 6.8 (NaN without references)
    counts : pandas.DataFrame, per (hand, object) counts
    settings : dict
    """

    summary: pd.DataFrame
    grasps: pd.DataFrame
    statistics: dict
    gsi_n: pd.DataFrame
    counts: pd.DataFrame
    settings: dict = field(default_factory=dict)


def resolve_predictor(model=None):
    """The predictor a benchmark uses: a model directory, or the shipped default.

    Parameters
    ----------
    model : str, Path, fitted GraspSuccessPredictor or None

    Returns
    -------
    (predictor, source) : fitted predictor and a description of where it came from
    """
    from graspq_core.learning import load_default_predictor, load_model
    if model is None:
        from graspq_core.learning import default_model_path
        return load_default_predictor(), f'shipped default ({default_model_path()})'
    if hasattr(model, 'predict_proba'):
        return model, 'in-memory predictor'
    if not Path(str(model)).is_dir():
        raise InputError(f'--model {model}: no such model directory')
    return load_model(str(model)), str(model)


def predict_classes(predictor, table, obj, hand=None):
    """Predicted class and probabilities of candidate grasps.

    Parameters
    ----------
    predictor : fitted GraspSuccessPredictor
    table : pandas.DataFrame, candidate rows (metric columns ``QA1..QD2``)
    obj : ObjectModel, for the object features (volume m^3, mass kg)
    hand : HandModel or None, for the closure features (rows with ``contacts`` and
        ``joint_positions`` as candidate tables have them)

    Returns
    -------
    labels : (n,) object, values in ROBUST / FRAGILE / FUTILE
    proba : (n, 3) float, columns in :data:`CLASS_NAMES` order
    """
    features = pd.DataFrame(index=table.index)
    for name in METRIC_NAMES:
        if name in table.columns:
            features[name] = pd.to_numeric(table[name], errors='coerce')
    if 'force_closure' in table.columns:
        features['force_closure'] = pd.to_numeric(table['force_closure'], errors='coerce')
    elif 'QC1' in features.columns:   # QC1 > 0 exactly in force closure
        features['force_closure'] = (features['QC1'] > 0).astype(float)
    features['object_volume'] = float(obj.volume)
    features['object_mass'] = float(obj.mass)
    features['gravity_x'], features['gravity_y'], features['gravity_z'] = 0.0, 0.0, -1.0
    if hand is not None and len(table):   # the closure features, from the rows' contacts
        from graspq_core.closure.features import features_of_row
        rows = [features_of_row(hand, row, np.array([0.0, 0.0, -1.0]), obj.center,
                                obj.distance_max) for row in table.to_dict('records')]
        for name in CLOSURE_FEATURES:
            features[name] = [r[name] for r in rows]
    if len(features) == 0:
        return np.zeros(0, dtype=object), np.zeros((0, 3))
    proba = predictor.predict_proba(features)
    return np.asarray(CLASS_NAMES, dtype=object)[np.argmax(proba, axis=1)], proba


def _sensitivity(obj, hand, candidates, references, variations, seed, jobs, progress,
                 engine=None):
    from graspq_core.analysis.sensitivity import run_sensitivity
    from graspq_core.closure import close_candidate
    order = np.random.default_rng(seed).permutation(len(candidates))
    # a pool costs a few seconds to spawn: only worth it for more than a handful of closures
    big = references * (variations + 1) >= 150
    return run_sensitivity(obj, hand, [candidates[i] for i in order], n=variations, seed=seed,
                           close=close_candidate, max_references=references,
                           jobs=jobs if big else 1, progress=progress,
                           engine=engine if big else None)


def _hand_on_object(hand, object_name, obj, out, params, seed, jobs, predictor, progress,
                    engine=None):
    """Close one hand's candidates on one object (``out/tables/<hand>/<object>``) and predict.

    Returns
    -------
    count_row : dict, closure counts; part : DataFrame, one row per closure with contact
    """
    from graspq_core.candidate_table import generate_table
    table_dir = out / 'tables' / hand.name / obj.id
    generate_table({'name': object_name}, str(hand.urdf_path.parent), table_dir,
                   seed=seed, jobs=jobs, params=params, progress=progress, engine=engine)
    table = pd.read_csv(table_dir / 'candidates.csv')
    status = table['status'].astype(str)
    ok = table[status == 'ok'].copy()
    fc = pd.to_numeric(ok['force_closure'], errors='coerce').fillna(0).astype(bool)
    count_row = {'hand': hand.name, 'object_id': obj.id, 'candidates': len(table),
                 'in_collision': int((status == 'in_collision').sum()),
                 'no_contact': int((status == 'no_contact').sum()),
                 'with_contact': len(ok), 'force_closure': int(fc.sum())}
    labels, proba = predict_classes(predictor, ok, obj, hand)
    part = ok[['candidate_id'] + [m for m in METRIC_NAMES if m in ok.columns]].copy()
    part.insert(0, 'object_id', obj.id)
    part.insert(0, 'hand', hand.name)
    part['force_closure'] = fc.to_numpy()
    part['predicted'] = labels
    for k, name in enumerate(CLASS_NAMES):
        part[f'p_{name.lower()}'] = proba[:, k] if len(proba) else []
    return count_row, part


def benchmark_hands(hands, objects, out_dir, candidates=100, seed=0, jobs=None, model=None,
                    sensitivity_references=2, sensitivity_variations=20, progress=True,
                    engine=None):
    """Generate, close and evaluate candidates of several hands on several objects.

    Parameters
    ----------
    hands : sequence of str, hand names or hand folders (variants)
    objects : sequence of str (built-in object ids) or dict (:func:`load_object` keyword
        arguments, e.g. a mesh path with its ``mass`` or ``density``)
    out_dir : str or Path, tables go to ``out_dir/tables``
    candidates : int, candidates per hand and object (Table 4.2 generator, ``max_candidates``)
    seed : int
    jobs : int or None, worker processes (default all cores)
    model : model directory, fitted predictor or None (the shipped default)
    sensitivity_references : int, references per hand and object for GSI_N (0: skip)
    sensitivity_variations : int, pose variations per reference
    progress : bool
    engine : EngineChoice, 'local', 'ray' or None (local); :func:`graspq_core.engine.make_engine`

    Returns
    -------
    BenchmarkResult
    """
    from graspq_core.analysis.sensitivity import SensitivityRun, gsi_n_by_group
    from graspq_core.analysis.threshold_files import read_threshold_file
    from graspq_core.analysis.variability import statistics_by_group
    from graspq_core.candidates import CandidateParams, generate_candidates
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object

    hands, objects = list(hands), list(objects)
    if not hands or not objects:
        raise InputError('give at least one hand and one object')
    if int(candidates) < 1:
        raise InputError('--candidates must be positive')
    if sensitivity_references < 0 or sensitivity_variations < 1:
        raise InputError('sensitivity references must be >= 0 and variations >= 1')
    predictor, model_source = resolve_predictor(model)
    models = [load_hand(h) for h in hands]
    names = [m.name for m in models]
    if len(set(names)) != len(names):
        raise InputError(f'hands must have distinct names, got {", ".join(names)}')
    # an object is a name or load_object's keyword arguments (a mesh path with its mass)
    specs = [o if isinstance(o, dict) else {'name': o} for o in objects]
    objects = [s['name'] for s in specs]
    loaded = {s['name']: load_object(**s) for s in specs}
    out = Path(out_dir)
    params = CandidateParams(sampler='thesis', max_candidates=int(candidates))
    count_rows, grasp_parts, runs, seconds = [], [], [], {}
    for hand in models:
        start = time.perf_counter()
        for object_name, obj in loaded.items():
            count_row, part = _hand_on_object(hand, object_name, obj, out, params, seed, jobs,
                                              predictor, progress, engine)
            count_rows.append(count_row)
            grasp_parts.append(part)
            if sensitivity_references > 0:
                cands = generate_candidates(obj, hand, params, seed=seed)
                if cands:
                    runs.append(_sensitivity(obj, hand, cands, sensitivity_references,
                                             sensitivity_variations, seed, jobs, progress,
                                             engine))
        seconds[hand.name] = time.perf_counter() - start
    counts = pd.DataFrame(count_rows)
    grasps = (pd.concat(grasp_parts, ignore_index=True) if grasp_parts else pd.DataFrame())
    for name in METRIC_NAMES:
        if name in grasps.columns:
            grasps[name] = pd.to_numeric(grasps[name], errors='coerce')
    metric_names = [m for m in INDEPENDENT_METRICS if m in grasps.columns]
    statistics = (statistics_by_group(grasps, 'hand', metric_names) if len(grasps) else {})
    ranges, medians, threshold_source = read_threshold_file(None)
    gsi = pd.DataFrame(np.nan, index=pd.Index(names, name='hand'), columns=metric_names)
    # closures the sensitivity made: every reference tried plus the variations of those kept
    sensitivity_closures = int(sum(len(r.reference_ids) + sum(r.skipped_references.values())
                                   + int(np.sum(r.n_generated)) for r in runs))
    if runs:
        run = SensitivityRun.concatenate(runs)
        if len(run.reference_ids):
            table = gsi_n_by_group(run, ranges, 'hand', medians)
            for hand_name in table.index:
                gsi.loc[hand_name] = table.loc[hand_name].reindex(metric_names).to_numpy()
    summary = counts.groupby('hand', sort=False)[list(COUNT_COLUMNS)].sum()
    summary = summary.reindex(names)
    summary.insert(0, 'objects', len(objects))
    shares = pd.DataFrame(np.nan, index=summary.index, columns=list(CLASS_NAMES))
    if len(grasps):
        for hand_name, rows in grasps.groupby('hand'):
            for name in CLASS_NAMES:
                shares.loc[hand_name, name] = float(np.mean(rows['predicted'] == name))
    for name in CLASS_NAMES:
        summary[name.lower()] = shares[name]
    summary['mean_gsi_n'] = gsi.mean(axis=1, skipna=True)
    summary['seconds'] = pd.Series(seconds)
    summary.index.name = 'hand'
    settings = {'hands': names, 'hand_sources': [str(m.urdf_path.parent) for m in models],
                'objects': [o.id for o in loaded.values()], 'candidates': int(candidates),
                'seed': int(seed), 'jobs': jobs, 'model': model_source,
                'model_synthetic': bool(getattr(predictor, 'card_', {}).get('synthetic', False)),
                'sensitivity_references': int(sensitivity_references),
                'sensitivity_variations': int(sensitivity_variations),
                'sensitivity_closures': sensitivity_closures,
                'thresholds': threshold_source}
    return BenchmarkResult(summary, grasps, statistics, gsi, counts, settings)


def write_benchmark_report(result, out_dir, title='Hand benchmark', extra_text=None):
    """Comparison table (markdown + CSV), plots and ``report.md`` of a benchmark.

    Parameters
    ----------
    result : BenchmarkResult
    out_dir : str or Path
    extra_text : str or None, a paragraph placed after the settings

    Returns
    -------
    dict, JSON-ready summary (``report`` is the path of report.md)
    """
    from graspq_core.analysis import hand_plots
    from graspq_core.analysis.runners import clean
    from graspq_core.analysis.report import Report

    out = Path(out_dir)
    s = result.settings
    report = Report(out, title)
    report.text(f'Hands: {", ".join(s["hands"])}. Objects ({len(s["objects"])}): '
                f'{", ".join(s["objects"])}. Up to {s["candidates"]} candidates per hand and '
                f'object (Table 4.2 generator, seed {s["seed"]}). Predictor: {s["model"]}'
                + (' (**trained on SYNTHETIC data: the shares are not real results**)'
                   if s.get('model_synthetic') else '') + '. Sensitivity: '
                + (f'{s["sensitivity_references"]} references x {s["sensitivity_variations"]} '
                   f'variations per hand and object (thesis: 20 x 50); thresholds '
                   f'{s["thresholds"]}.' if s['sensitivity_references'] else 'skipped.'))
    report.text('Like the thesis (6.4), the class shares are predictions of a model, not '
                'measured outcomes: read them as a comparison of designs under that model.')
    if extra_text:
        report.text(extra_text)
    report.heading('Comparison (like thesis Table 6.14)')
    report.text('Counts summed over the objects; `with_contact` = grasps (closed with at least '
                'one contact), `force_closure` among them; robust / fragile / futile are shares '
                'of the grasps with contact.')
    report.table(result.summary, digits=3)
    report.csv(result.summary, 'comparison.csv')
    shares = result.summary[[c.lower() for c in CLASS_NAMES]].copy()
    shares.columns = list(CLASS_NAMES)
    report.image(hand_plots.class_share_bars(shares, out / 'class_shares.png'),
                 'Robust (green) / Fragile (yellow) / Futile (red) shares (like thesis Fig. 6.6)')
    report.heading('Feasible candidates per object')
    report.table(result.counts, index=False)
    report.csv(result.counts, 'counts.csv', index=False)
    if result.statistics:
        report.heading('Metric statistics per hand (like thesis Tables 6.1-6.7)')
        names = list(result.statistics)
        report.image(hand_plots.metric_boxes(result.grasps, names, out / 'metric_boxes.png'),
                     'metrics per hand: box P25-P75, whiskers P10-P90, line median')
        long = pd.concat(result.statistics, names=['metric'])
        report.csv(long, 'statistics_by_hand.csv')
        for name, table in result.statistics.items():
            report.heading(name, level=3)
            report.table(table)
    report.heading('GSI_N per hand and metric, % (like thesis Table 6.8)')
    report.table(result.gsi_n, digits=2)
    report.csv(result.gsi_n, 'gsi_by_hand.csv')
    report.csv(result.grasps, 'grasps.csv', index=False)
    report.json(clean(s), 'settings.json')
    report.text('Files: ' + ', '.join(f'[{n}]({n})' for n in (
        'comparison.csv', 'counts.csv', 'statistics_by_hand.csv', 'gsi_by_hand.csv', 'grasps.csv',
        'settings.json')) + '; candidate tables: `tables/<hand>/<object>/candidates.csv` in '
        'the run folder.')
    path = report.write()
    return clean({'report': str(path), 'settings': s,
                  'summary': json.loads(result.summary.reset_index().to_json(orient='records')),
                  'gsi_n': json.loads(result.gsi_n.to_json(orient='index'))})


def timing_note(result):
    """One line: closure seconds per candidate over the run (for extrapolating bigger runs)."""
    total = float(result.summary['candidates'].sum())
    secs = float(result.summary['seconds'].sum())
    return f'{secs:.1f} s for {int(total)} candidates ({1000 * secs / max(total, 1):.1f} ms each)'
