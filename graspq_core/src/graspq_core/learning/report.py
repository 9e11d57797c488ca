"""``graspq report``: markdown tables and PNG plots in the style of thesis chapter 5.

Written to ``out_dir``: ``report.md`` (all tables, plots linked), ``report.json`` (the same numbers)
and PNGs: ``hist_<metric>.png`` (stable / unstable histograms), ``confusion_*.png``, ``roc.png``,
``reliability.png``. Every model is fitted on the training split only and scored on the test split
(``split``); baselines are chosen on the training split too.
"""

import json
import os
import sys

import numpy as np
from sklearn.metrics import roc_auc_score

from graspq_core.learning import datasets, evaluation, splits, zoo
from graspq_core.constants import CLASSES, FAIL, METRIC_NAMES, SUCCESS
from graspq_core.labels import binary_labels
from graspq_core.learning.persistence import _clean, _json_default
from graspq_core.learning.predictor import GraspSuccessPredictor


def _plt():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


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
    plt = _plt()
    files = []
    for name in metrics:
        if name not in table.columns:
            continue
        values = np.asarray(table[name], dtype=float)
        ok = np.isfinite(values)
        if not ok.any():
            continue
        edges = np.histogram_bin_edges(values[ok], bins=bins)
        fig, ax = plt.subplots(figsize=(4, 3))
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
        plt.close(fig)
        files.append(fname)
    return files


def plot_confusion(confusion, labels, title, path):
    """Write a confusion matrix (rows true, columns predicted) as a PNG."""
    plt = _plt()
    m = np.asarray(confusion, dtype=float)
    fig, ax = plt.subplots(figsize=(3.6, 3.2))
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
    plt.close(fig)


def plot_roc(y, curves, path):
    """ROC curves of several scores. ``curves``: dict label -> (n,) score (higher = success)."""
    from sklearn.metrics import roc_auc_score, roc_curve
    plt = _plt()
    fig, ax = plt.subplots(figsize=(4.2, 4))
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
    plt.close(fig)


def plot_reliability(y, p, path, n_bins=10):
    """Reliability diagram: observed success rate against predicted probability."""
    plt = _plt()
    bins = np.minimum((np.clip(p, 0, 1) * n_bins).astype(int), n_bins - 1)
    xs, ys = [], []
    for b in range(n_bins):
        mask = bins == b
        if mask.any():
            xs.append(p[mask].mean())
            ys.append(y[mask].mean())
    fig, ax = plt.subplots(figsize=(3.6, 3.4))
    ax.plot([0, 1], [0, 1], 'k:', lw=0.8)
    ax.plot(xs, ys, 'o-')
    ax.set_xlabel('predicted success probability')
    ax.set_ylabel('observed success rate')
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _signed(table, rule, source):
    column = f'cand_{rule.name}' if source == 'candidate' else rule.name
    return rule.direction_ * np.asarray(table[column], dtype=float)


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
    from tqdm import tqdm
    os.makedirs(out_dir, exist_ok=True)
    table = datasets.prepare(table)
    train_idx, test_idx = splits.train_test_indices(table, split, test_size, seed)
    train, test = table.iloc[train_idx], table.iloc[test_idx]
    steps = ['data', 'histograms', 'single metrics'] + [f'compare {t}' for t in
                                                          ('binary', 'fragile', 'robust', 'three')]
    steps += ['ablation', 'predictor', 'plots']
    bar = tqdm(steps, file=sys.stderr, disable=None if progress else True, desc='report')
    results = {'split': split, 'seed': seed, 'n_train': len(train), 'n_test': len(test),
               'summary': datasets.summary(table),
               'test_objects': sorted(test['object_id'].unique().tolist())}
    md = ['# graspq success-prediction report', '']
    if results['summary']['synthetic']:
        md += ['**SYNTHETIC DATA: these numbers test the software, they are not results.**', '']
    s = results['summary']
    md += [f'{s["n"]} scored tries, {len(s["objects"])} objects, hands {", ".join(s["hands"])}, '
           f'{s["n_clusters"]} clusters, {s["n_groups"]} candidates. Split: held-out **{split}** '
           f'(seed {seed}): {len(train)} train / {len(test)} test tries. Test objects: '
           f'{", ".join(results["test_objects"])}.', '']

    bar.set_postfix_str('data')
    view_rows = []
    for name in ('FS', 'CS', 'SS', 'GS'):
        v = datasets.view(table, name)
        view_rows.append([name, int((v['score'] == SUCCESS).sum()),
                          int((v['score'] == FAIL).sum()), len(v)])
    for name, v in datasets.view(table, 'OGS').items():
        view_rows.append([name, int((v['score'] == SUCCESS).sum()),
                          int((v['score'] == FAIL).sum()), len(v)])
    results['views'] = view_rows
    groups = table.groupby('group_id')['group_label'].first().value_counts()
    md += ['## Datasets (thesis Table 5.6)', '',
           markdown_table(['view', 'stable', 'unstable', 'grasps'], view_rows), '',
           'Candidates by group label: ' + ', '.join(f'{c} {int(groups.get(c, 0))}'
                                                     for c in CLASSES), '']
    bar.update()

    bar.set_postfix_str('histograms')
    files = plot_histograms(table, out_dir)
    md += ['## Stable / unstable distributions per metric', '',
           ' '.join(f'![{f}]({f})' for f in files), '']
    bar.update()

    bar.set_postfix_str('single metrics')
    rules = evaluation.fit_single_metric_rules(train)
    test_acc = evaluation.rule_scores(rules, test)
    y_test = binary_labels(test['score'])
    metric_rows = []
    for name, rule in rules.items():
        auc = float('nan')
        signed = _signed(test, rule, 'try')
        ok = np.isfinite(signed)
        if len(np.unique(y_test[ok])) == 2:
            auc = float(roc_auc_score(y_test[ok], signed[ok]))
        metric_rows.append([name, '>=' if rule.direction_ > 0 else '<=', rule.threshold_,
                            rule.train_accuracy_, test_acc.get(name), auc])
    best = evaluation.best_rule(rules)
    results['single_metrics'] = metric_rows
    results['best_single_metric'] = {'name': best, 'test_accuracy': test_acc.get(best)}
    md += ['## Single metrics (threshold chosen on the training split)', '',
           markdown_table(['metric', 'rule', 'threshold', 'train acc', 'test acc', 'test AUC'],
                          metric_rows), '',
           f'Best single metric (by training accuracy): **{best}**, test accuracy '
           f'{_fmt(test_acc.get(best))}. Null error rate of the test split: '
           f'{_fmt(evaluation.null_error_rate(y_test))}.', '']
    physics = evaluation.physics_baseline(test)
    results['physics'] = physics
    if physics:
        md += [f'Physics baseline (`physics_success_rate`): test accuracy '
               f'{_fmt(physics["accuracy"])}, AUC {_fmt(physics["auc"])}'
               + (f', {_fmt(physics["seconds_per_candidate"])} s per candidate'
                  if 'seconds_per_candidate' in physics else '') + '.', '']
    bar.update()

    results['comparison'] = {}
    titles = {'binary': 'success (binary)', 'fragile': 'Fragile vs homogeneous (step 1)',
              'robust': 'Robust vs Futile (step 2, homogeneous only)', 'three': '3-class'}
    for target in ('binary', 'fragile', 'robust', 'three'):
        bar.set_postfix_str(f'compare {target}')
        rows = evaluation.compare_classifiers(table, split, 'QM', target=target,
                                              classifiers=classifiers, grid=grid,
                                              n_splits=n_splits, test_size=test_size, seed=seed,
                                              gp_max_train=gp_max_train)
        results['comparison'][target] = rows
        if target == 'three':
            out = [[r['classifier'], f'{_fmt(r["cv_accuracy"])} ± {_fmt(r["cv_std"])}',
                    r['test']['accuracy'], r['test']['f1_macro'], r['test']['null_error_rate']]
                   for r in rows]
            header = ['classifier', f'train {n_splits}-fold CV', 'test acc', 'test F1 macro',
                      'null error']
        else:
            out = [[r['classifier'], f'{_fmt(r["cv_accuracy"])} ± {_fmt(r["cv_std"])}'] +
                   [r['test'][k] for k in ('accuracy', 'precision', 'recall', 'f1', 'auc',
                                           'brier', 'ece', 'null_error_rate')] for r in rows]
            header = ['classifier', f'train {n_splits}-fold CV', 'acc', 'prec', 'rec', 'F1',
                      'AUC', 'Brier', 'ECE', 'null error']
        md += [f'## Model comparison: {titles[target]}, signal QM', '',
               markdown_table(header, out), '']
        if target == 'binary' and 'gp' in classifiers:
            md += [f'(The GP is fitted on at most {gp_max_train} random training tries.)', '']
        bar.update()

    bar.set_postfix_str('ablation')
    ablation = []
    for name in ablation_classifiers:
        row = [name]
        for signal in datasets.SIGNALS:
            r = evaluation.compare_classifiers(table, split, signal, classifiers=(name,),
                                               grid=grid, n_splits=min(n_splits, 5),
                                               test_size=test_size, seed=seed)[0]
            row.append(r['test']['accuracy'])
        ablation.append(row)
    results['ablation'] = ablation
    md += ['## Input-signal ablation (binary test accuracy)', '',
           markdown_table(['classifier'] + list(datasets.SIGNALS), ablation), '']
    bar.update()

    bar.set_postfix_str('predictor')
    if model is None:
        model = GraspSuccessPredictor(grid=grid, cv_split=split if split != 'random' else 'groups',
                                      seed=seed).fit(train)
        origin = 'fitted on the training split'
    else:
        seen = set(results['test_objects']) & set(model.training_summary_.get('objects', []))
        origin = ('given model; its training data shares no object with this test split'
                  if not seen else 'given model; CAUTION: it was trained on test-split object(s) '
                  + ', '.join(sorted(seen)))
    doc = model.score_table(test)
    results['predictor'] = {'origin': origin, 'scores': doc,
                            'model_info': model.model_info_}
    md += [f'## GraspSuccessPredictor ({origin})', '',
           markdown_table(['task', 'classifier', 'test accuracy', 'null error'], [
               ['binary success', model.model_info_['binary']['classifier'],
                doc['binary']['accuracy'], doc['binary']['null_error_rate']],
               ['fragile filter', model.model_info_['fragile']['classifier'],
                doc['fragile_filter']['accuracy'], doc['fragile_filter']['null_error_rate']],
               ['Robust vs Futile', model.model_info_['robust']['classifier'],
                doc['robust_vs_futile']['accuracy'], doc['robust_vs_futile']['null_error_rate']],
               ['3-class, two-step', '-', doc['three_class']['accuracy'],
                doc['three_class']['null_error_rate']],
               ['3-class, direct', model.model_info_['three']['classifier'],
                doc['direct_three_class']['accuracy'],
                doc['direct_three_class']['null_error_rate']],
           ]), '',
           f'Binary: F1 {_fmt(doc["binary"]["f1"])}, AUC {_fmt(doc["binary"]["auc"])}, Brier '
           f'{_fmt(doc["binary"]["brier"])}, ECE {_fmt(doc["binary"]["ece"])}.', '']
    bar.update()

    bar.set_postfix_str('plots')
    plot_confusion(doc['three_class']['confusion'], CLASSES, 'two-step',
                   os.path.join(out_dir, 'confusion_two_step.png'))
    plot_confusion(doc['direct_three_class']['confusion'], CLASSES, 'direct 3-class',
                   os.path.join(out_dir, 'confusion_direct.png'))
    p_success = model.predict_success_proba(model.table_matrix(test))
    cm_binary = [[int(np.sum((y_test == t) & ((p_success >= 0.5) == p))) for p in (1, 0)]
                 for t in (1, 0)]
    plot_confusion(cm_binary, ['success', 'fail'], 'binary',
                   os.path.join(out_dir, 'confusion_binary.png'))
    curves = {'predictor': p_success, f'{best} (best single)': _signed(test, rules[best], 'try')}
    if 'QC1' in rules:
        curves['QC1'] = _signed(test, rules['QC1'], 'try')
    if physics:
        curves['physics'] = np.asarray(test['physics_success_rate'], float)
    plot_roc(y_test, curves, os.path.join(out_dir, 'roc.png'))
    plot_reliability(y_test.astype(float), p_success, os.path.join(out_dir, 'reliability.png'))
    md += ['## Plots', '', '![confusion two-step](confusion_two_step.png) '
           '![confusion direct](confusion_direct.png) ![confusion binary](confusion_binary.png)',
           '', '![ROC](roc.png) ![reliability](reliability.png)', '']
    bar.update()
    bar.close()
    with open(os.path.join(out_dir, 'report.md'), 'w') as f:
        f.write('\n'.join(md))
    with open(os.path.join(out_dir, 'report.json'), 'w') as f:
        json.dump(_clean(results), f, indent=1, default=_json_default)
    return results
