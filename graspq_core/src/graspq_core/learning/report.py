"""``graspq report``: markdown tables and PNG plots in the style of thesis chapter 5.

Written to ``out_dir``: ``report.md`` (all tables, plots linked), ``report.json`` (the same numbers)
and PNGs: ``hist_<metric>.png`` (stable / unstable histograms), ``confusion_*.png``, ``roc.png``,
``reliability.png``. Every model is fitted on the training split only and scored on the test split
(``split``); baselines are chosen on the training split too.
"""

import json
import functools
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from sklearn.metrics import roc_auc_score

from graspq_core.learning import datasets, evaluation, splits, zoo
from graspq_core.constants import CLASSES, FAIL, METRIC_NAMES, SUCCESS
from graspq_core.engine import progress as engine_progress
from graspq_core.errors import InputError
from graspq_core.labels import binary_labels
from graspq_core.learning.persistence import _clean, _json_default
from graspq_core.learning.predictor import GraspSuccessPredictor


def _figure(figsize):
    """A figure on its own Agg canvas (pyplot's backend is left alone) and its axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig, fig.subplots()


def _fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return '-'
    if isinstance(v, float):
        return f'{v:.{digits}f}'
    return str(v)


def markdown_table(header, rows):
    """Markdown table text from a header list and rows of values."""
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(_fmt(v) for v in row) + ' |' for row in rows]
    return '\n'.join(lines)


def plot_histograms(table, out_dir, metrics=METRIC_NAMES, bins=20):
    """One PNG per metric: its distribution over stable (SUCCESS) and unstable (FAIL) tries.

    Returns
    -------
    files : list of str, file names written (relative to ``out_dir``)
    """
    files = []
    for name in metrics:
        if name not in table.columns:
            continue
        values = np.asarray(table[name], dtype=float)
        ok = np.isfinite(values)
        if not ok.any():
            continue
        edges = np.histogram_bin_edges(values[ok], bins=bins)
        fig, ax = _figure((4, 3))
        for score, colour in ((SUCCESS, 'tab:green'), (FAIL, 'tab:red')):
            v = values[ok & (table['score'] == score).to_numpy()]
            ax.hist(v, bins=edges, alpha=0.55, color=colour,
                    label=f'{"stable" if score == SUCCESS else "unstable"} ({len(v)})')
        ax.set_xlabel(name)
        ax.set_ylabel('tries')
        ax.legend(fontsize=7)
        fig.tight_layout()
        fname = f'hist_{name}.png'
        fig.savefig(os.path.join(out_dir, fname), dpi=90)
        files.append(fname)
    return files


def plot_confusion(confusion, labels, title, path):
    """Write a confusion matrix (rows true, columns predicted) as a PNG."""
    m = np.asarray(confusion, dtype=float)
    fig, ax = _figure((3.6, 3.2))
    ax.imshow(m, cmap='Blues')
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            dark = m[i, j] > 0.6 * max(m.max(), 1)
            ax.text(j, i, int(m[i, j]), ha='center', va='center', fontsize=9,
                    color='white' if dark else 'black')
    ax.set_xticks(range(len(labels)), labels, fontsize=7)
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set_xlabel('predicted')
    ax.set_ylabel('true')
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def plot_roc(y, curves, path):
    """ROC curves of several scores. ``curves``: dict label -> (n,) score (higher = success)."""
    from sklearn.metrics import roc_auc_score, roc_curve
    fig, ax = _figure((4.2, 4))
    for label, score in curves.items():
        score = np.asarray(score, dtype=float)
        ok = np.isfinite(score)
        if len(np.unique(y[ok])) < 2:
            continue
        fpr, tpr, _ = roc_curve(y[ok], score[ok])
        ax.plot(fpr, tpr, label=f'{label} (AUC {roc_auc_score(y[ok], score[ok]):.2f})')
    ax.plot([0, 1], [0, 1], 'k:', lw=0.8)
    ax.set_xlabel('false positive rate')
    ax.set_ylabel('true positive rate')
    ax.legend(fontsize=7, loc='lower right')
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def plot_reliability(y, p, path, n_bins=10):
    """Reliability diagram: observed success rate against predicted probability."""
    bins = np.minimum((np.clip(p, 0, 1) * n_bins).astype(int), n_bins - 1)
    xs, ys = [], []
    for b in range(n_bins):
        mask = bins == b
        if mask.any():
            xs.append(p[mask].mean())
            ys.append(y[mask].mean())
    fig, ax = _figure((3.6, 3.4))
    ax.plot([0, 1], [0, 1], 'k:', lw=0.8)
    ax.plot(xs, ys, 'o-')
    ax.set_xlabel('predicted success probability')
    ax.set_ylabel('observed success rate')
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def _signed(table, rule, source):
    column = f'cand_{rule.name}' if source == 'candidate' else rule.name
    return rule.direction_ * np.asarray(table[column], dtype=float)


@dataclass
class _Report:
    """What the sections of one report share."""

    table: Any  # DataFrames
    train: Any
    test: Any
    out_dir: str
    options: dict
    results: dict = field(default_factory=dict)
    rules: dict | None = None
    best: str | None = None
    model: Any = None
    doc: dict | None = None

    @property
    def y_test(self):
        return binary_labels(self.test['score'])


def write_report(table, out_dir, model=None, split='objects', seed=0,
                 classifiers=zoo.CLASSIFIERS, ablation_classifiers=('knn', 'tree'),
                 grid='small', n_splits=10, test_size=0.2, progress=True, gp_max_train=400):
    """Write the report of a try table (and optionally a trained model) to ``out_dir``.

    Parameters
    ----------
    table : try table
    model : fitted GraspSuccessPredictor or None (None: one is fitted on the training split,
      ``classifier='auto'`` with the given ``grid``)
    split : how the test split is held out (:data:`graspq_core.learning.splits.SPLITS`)
    classifiers : classifiers compared (all seven by default)
    ablation_classifiers : classifiers of the signal-ablation table
    grid : hyper-parameter grid size for every search
    n_splits : CV folds on the training split (thesis: 10)
    gp_max_train : int, the GP of the comparison tables is fitted on at most this many tries

    Returns
    -------
    results : dict, everything in ``report.json``
    """
    os.makedirs(out_dir, exist_ok=True)
    table = datasets.prepare(table)
    train_idx, test_idx = splits.train_test_indices(table, split, test_size, seed)
    report = _Report(table, table.iloc[train_idx], table.iloc[test_idx], out_dir, dict(
        split=split, seed=seed, classifiers=classifiers, ablation_classifiers=ablation_classifiers,
        grid=grid, n_splits=n_splits, test_size=test_size, gp_max_train=gp_max_train),
        model=model)
    sections = [('data', _datasets_section), ('histograms', _histograms_section),
                ('single metrics', _single_metrics_section)]
    sections += [(f'compare {t}', functools.partial(_comparison_section, target=t))
                 for t in ('binary', 'fragile', 'robust', 'three')]
    sections += [('ablation', _ablation_section), ('predictor', _predictor_section),
                 ('plots', _plots_section)]
    md = _header(report)
    with engine_progress(len(sections), 'report', 'section', progress) as bar:
        for name, section in sections:
            bar.set_postfix_str(name)
            md += section(report)
            bar.update()
    with open(os.path.join(out_dir, 'report.md'), 'w') as f:
        f.write('\n'.join(md))
    with open(os.path.join(out_dir, 'report.json'), 'w') as f:
        json.dump(_clean(report.results), f, indent=1, default=_json_default)
    return report.results


def _header(report):
    table, train, test, o = report.table, report.train, report.test, report.options
    report.results.update({'split': o['split'], 'seed': o['seed'], 'n_train': len(train),
                           'n_test': len(test), 'summary': datasets.summary(table),
                           'test_objects': sorted(test['object_id'].unique().tolist())})
    md = ['# graspq success-prediction report', '']
    s = report.results['summary']
    if s['synthetic']:
        md += ['**SYNTHETIC DATA: these numbers test the software, they are not results.**', '']
    md += [f'{s["n"]} scored tries, {len(s["objects"])} objects, hands {", ".join(s["hands"])}, '
           f'{s["n_clusters"]} clusters, {s["n_groups"]} candidates. Split: held-out '
           f'**{o["split"]}** (seed {o["seed"]}): {len(train)} train / {len(test)} test tries. '
           f'Test objects: {", ".join(report.results["test_objects"])}.', '']
    return md


def _datasets_section(report):
    table = report.table
    view_rows = []
    views = [(name, datasets.view(table, name)) for name in ('FS', 'CS', 'SS', 'GS')]
    for name, v in views + list(datasets.view(table, 'OGS').items()):
        view_rows.append([name, int((v['score'] == SUCCESS).sum()),
                          int((v['score'] == FAIL).sum()), len(v)])
    report.results['views'] = view_rows
    groups = table.groupby('group_id')['group_label'].first().value_counts()
    return ['## Datasets (thesis Table 5.6)', '',
            markdown_table(['view', 'stable', 'unstable', 'grasps'], view_rows), '',
            'Candidates by group label: ' + ', '.join(f'{c} {int(groups.get(c, 0))}'
                                                      for c in CLASSES), '']


def _histograms_section(report):
    files = plot_histograms(report.table, report.out_dir)
    return ['## Stable / unstable distributions per metric', '',
            ' '.join(f'![{f}]({f})' for f in files), '']


def _single_metrics_section(report):
    train, test = report.train, report.test
    report.rules = rules = evaluation.fit_single_metric_rules(train)
    test_acc = evaluation.rule_scores(rules, test)
    y_test = report.y_test
    metric_rows = []
    for name, rule in rules.items():
        auc = float('nan')
        signed = _signed(test, rule, 'try')
        ok = np.isfinite(signed)
        if len(np.unique(y_test[ok])) == 2:
            auc = float(roc_auc_score(y_test[ok], signed[ok]))
        metric_rows.append([name, '>=' if rule.direction_ > 0 else '<=', rule.threshold_,
                            rule.train_accuracy_, test_acc.get(name), auc])
    report.best = best = evaluation.best_rule(rules)
    report.results['single_metrics'] = metric_rows
    report.results['best_single_metric'] = {'name': best, 'test_accuracy': test_acc.get(best)}
    md = ['## Single metrics (threshold chosen on the training split)', '',
          markdown_table(['metric', 'rule', 'threshold', 'train acc', 'test acc', 'test AUC'],
                         metric_rows), '',
          f'Best single metric (by training accuracy): **{best}**, test accuracy '
          f'{_fmt(test_acc.get(best))}. Null error rate of the test split: '
          f'{_fmt(evaluation.null_error_rate(y_test))}.', '']
    physics = report.results['physics'] = evaluation.physics_baseline(test)
    if physics:
        md += [f'Physics baseline (`physics_success_rate`): test accuracy '
               f'{_fmt(physics["accuracy"])}, AUC {_fmt(physics["auc"])}'
               + (f', {_fmt(physics["seconds_per_candidate"])} s per candidate'
                  if 'seconds_per_candidate' in physics else '') + '.', '']
    return md


_TITLES = {'binary': 'success (binary)', 'fragile': 'Fragile vs homogeneous (step 1)',
           'robust': 'Robust vs Futile (step 2, homogeneous only)', 'three': '3-class'}


def _comparison_section(report, target):
    o = report.options
    rows = evaluation.compare_classifiers(report.table, o['split'], 'QM', target=target,
                                          classifiers=o['classifiers'], grid=o['grid'],
                                          n_splits=o['n_splits'], test_size=o['test_size'],
                                          seed=o['seed'], gp_max_train=o['gp_max_train'])
    report.results.setdefault('comparison', {})[target] = rows
    cv = f'train {o["n_splits"]}-fold CV'
    if target == 'three':
        out = [[r['classifier'], f'{_fmt(r["cv_accuracy"])} ± {_fmt(r["cv_std"])}',
                r['test']['accuracy'], r['test']['f1_macro'], r['test']['null_error_rate']]
               for r in rows]
        header = ['classifier', cv, 'test acc', 'test F1 macro', 'null error']
    else:
        out = [[r['classifier'], f'{_fmt(r["cv_accuracy"])} ± {_fmt(r["cv_std"])}'] +
               [r['test'][k] for k in ('accuracy', 'precision', 'recall', 'f1', 'auc',
                                       'brier', 'ece', 'null_error_rate')] for r in rows]
        header = ['classifier', cv, 'acc', 'prec', 'rec', 'F1', 'AUC', 'Brier', 'ECE',
                  'null error']
    md = [f'## Model comparison: {_TITLES[target]}, signal QM', '', markdown_table(header, out),
          '']
    if target == 'binary' and 'gp' in o['classifiers']:
        md += [f'(The GP is fitted on at most {o["gp_max_train"]} random training tries.)', '']
    return md


def _has_signal(table, signal):
    try:
        datasets.feature_matrix(table.head(1), signal)
    except InputError:
        return False
    return True


def _ablation_section(report):
    o = report.options
    ablation = []
    # the signals the executed grasps have (the closure features are the candidate's only)
    signals = [s for s in datasets.SIGNALS if _has_signal(report.table, s)]
    for name in o['ablation_classifiers']:
        row = [name]
        for signal in signals:
            r = evaluation.compare_classifiers(report.table, o['split'], signal,
                                               classifiers=(name,), grid=o['grid'],
                                               n_splits=min(o['n_splits'], 5),
                                               test_size=o['test_size'], seed=o['seed'])[0]
            row.append(r['test']['accuracy'])
        ablation.append(row)
    report.results['ablation'] = ablation
    return ['## Input-signal ablation (binary test accuracy)', '',
            markdown_table(['classifier'] + signals, ablation), '']


def _predictor_section(report):
    o = report.options
    model = report.model
    if model is None:
        split = o['split']
        model = GraspSuccessPredictor(grid=o['grid'],
                                      cv_split=split if split != 'random' else 'groups',
                                      seed=o['seed']).fit(report.train)
        origin = 'fitted on the training split'
    else:
        seen = set(report.results['test_objects']) & set(
            model.training_summary_.get('objects', []))
        origin = ('given model; its training data shares no object with this test split'
                  if not seen else 'given model; CAUTION: it was trained on test-split object(s) '
                  + ', '.join(sorted(seen)))
    report.model = model
    report.doc = doc = model.score_table(report.test)
    report.results['predictor'] = {'origin': origin, 'scores': doc,
                                   'model_info': model.model_info_}
    info = model.model_info_
    return [f'## GraspSuccessPredictor ({origin})', '',
            markdown_table(['task', 'classifier', 'test accuracy', 'null error'], [
                ['binary success', info['binary']['classifier'],
                 doc['binary']['accuracy'], doc['binary']['null_error_rate']],
                ['fragile filter', info['fragile']['classifier'],
                 doc['fragile_filter']['accuracy'], doc['fragile_filter']['null_error_rate']],
                ['Robust vs Futile', info['robust']['classifier'],
                 doc['robust_vs_futile']['accuracy'], doc['robust_vs_futile']['null_error_rate']],
                ['3-class, two-step', '-', doc['three_class']['accuracy'],
                 doc['three_class']['null_error_rate']],
                ['3-class, direct', info['three']['classifier'],
                 doc['direct_three_class']['accuracy'],
                 doc['direct_three_class']['null_error_rate']],
            ]), '',
            f'Binary: F1 {_fmt(doc["binary"]["f1"])}, AUC {_fmt(doc["binary"]["auc"])}, Brier '
            f'{_fmt(doc["binary"]["brier"])}, ECE {_fmt(doc["binary"]["ece"])}.', '']


def _plots_section(report):
    out_dir, doc, model, test = report.out_dir, report.doc, report.model, report.test
    y_test = report.y_test
    plot_confusion(doc['three_class']['confusion'], CLASSES, 'two-step',
                   os.path.join(out_dir, 'confusion_two_step.png'))
    plot_confusion(doc['direct_three_class']['confusion'], CLASSES, 'direct 3-class',
                   os.path.join(out_dir, 'confusion_direct.png'))
    p_success = model.predict_success_proba(model.table_matrix(test))
    cm_binary = [[int(np.sum((y_test == t) & ((p_success >= 0.5) == p))) for p in (1, 0)]
                 for t in (1, 0)]
    plot_confusion(cm_binary, ['success', 'fail'], 'binary',
                   os.path.join(out_dir, 'confusion_binary.png'))
    rules, best = report.rules, report.best
    curves = {'predictor': p_success, f'{best} (best single)': _signed(test, rules[best], 'try')}
    if 'QC1' in rules:
        curves['QC1'] = _signed(test, rules['QC1'], 'try')
    if report.results.get('physics'):
        curves['physics'] = np.asarray(test['physics_success_rate'], float)
    plot_roc(y_test, curves, os.path.join(out_dir, 'roc.png'))
    plot_reliability(y_test.astype(float), p_success, os.path.join(out_dir, 'reliability.png'))
    return ['## Plots', '', '![confusion two-step](confusion_two_step.png) '
            '![confusion direct](confusion_direct.png) ![confusion binary](confusion_binary.png)',
            '', '![ROC](roc.png) ![reliability](reliability.png)', '']
