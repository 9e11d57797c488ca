"""``graspq train``, ``graspq score``, ``graspq report``: success prediction from try tables."""

import json
import sys

from graspq_core.constants import SPLITS
from graspq_core.cli.ranges import HELD_OUT_SHARE, SEED, integer


def _load_tries(paths):
    """datasets.load_tries after checking that no row of the tables is short (pandas fills the
    missing fields of a truncated last row with NaN and scores it silently)."""
    import csv
    import os

    from graspq_core.errors import InputError
    from graspq_core.learning import datasets
    for path in [paths] if isinstance(paths, (str, os.PathLike)) else paths:
        table = os.path.join(path, 'tries.csv') if os.path.isdir(path) else path
        if not os.path.isfile(table):
            continue  # load_tries says so
        try:
            with open(table, newline='', encoding='utf-8') as f:
                rows = csv.reader(f)
                width = len(next(rows, []))
                for row in rows:
                    if row and len(row) != width:
                        raise InputError(f'{table}: line {rows.line_num} has {len(row)} fields, '
                                         f'the header {width} (truncated or malformed row)')
        except UnicodeDecodeError:
            raise InputError(f'{table}: not UTF-8 text') from None
        except csv.Error as exc:
            raise InputError(f'{table}: not a readable CSV ({exc})') from None
    return datasets.load_tries(paths)


def _train(args):
    from tqdm import tqdm
    from graspq_core.learning import splits
    from graspq_core.learning.persistence import save_model
    from graspq_core.learning.predictor import GraspSuccessPredictor
    from graspq_core.errors import InputError
    if args.folds < 2:
        raise InputError(f'--folds must be at least 2, got {args.folds}')
    table = _load_tries(args.data)
    train_idx, test_idx = splits.train_test_indices(table, args.split, args.test_size, args.seed,
                                                    test_hand=args.test_hand)
    train, test = table.iloc[train_idx], table.iloc[test_idx]
    predictor = GraspSuccessPredictor(
        classifier=args.classifier, features=args.features, source=args.source,
        label_by=args.label_by, cv_split=args.split if args.split != 'random' else 'groups',
        grid=args.grid, n_splits=args.folds, scoring=args.scoring, seed=args.seed,
        calibration=args.calibration)
    bar = tqdm(file=sys.stderr, disable=None, desc='train', unit='fit')

    def progress(what):
        bar.set_postfix_str(what)
        bar.update()

    predictor.fit(train, progress=progress)
    scores = predictor.score_table(test)
    split_info = {'how': args.split, 'seed': args.seed, 'test_size': args.test_size,
                  'n_train': int(len(train)), 'n_test': int(len(test)),
                  'test_objects': sorted(test['object_id'].unique().tolist()),
                  'test_hands': sorted(test['hand'].unique().tolist())}
    trained_on = 'train split'
    if args.refit_all:
        predictor.fit(table, progress=progress)
        trained_on = 'all data (scores are from the train/test evaluation before the refit)'
    bar.close()
    card = save_model(predictor, args.out, scores={'test': scores},
                      extra={'split': split_info, 'trained_on': trained_on,
                             'datasets': [str(d) for d in args.data]})
    _plot_reliability(scores.get('reliability') or [], scores['binary'],
                      f'{args.out}/reliability.png')
    if args.json:
        print(json.dumps({'model': args.out, 'split': split_info, 'test': card['scores']['test'],
                          'model_info': card['model_info'], 'synthetic': card['synthetic']}))
    else:
        t = card['scores']['test']
        print(f'model written to {args.out} ({trained_on}); held-out {args.split} test, '
              f'{split_info["n_test"]} tries: binary accuracy {t["binary"]["accuracy"]:.3f}, '
              f'fragile filter {t["fragile_filter"]["accuracy"]:.3f}, Robust vs Futile '
              f'{_f(t["robust_vs_futile"]["accuracy"])}, best single metric '
              f'{t["best_single_metric"]["name"]} {t["best_single_metric"]["accuracy"]:.3f}')
    return 0


def _rankers(args):
    """Grouped CV over the training objects of every ordering (learning.ranking_eval)."""
    import os

    import numpy as np
    from tqdm import tqdm
    from graspq_core.learning import splits
    from graspq_core.learning.ranking_eval import compare
    table = _load_tries(args.data)
    train_idx, test_idx = splits.train_test_indices(table, 'objects', args.test_size, args.seed)
    held_out = sorted(table.iloc[test_idx]['object_id'].unique().tolist())
    train = table.iloc[train_idx]
    models = [m for m in args.models.split(',') if m]
    bar = tqdm(file=sys.stderr, disable=None, desc='rankers', unit='fit')

    def progress(what):
        bar.set_postfix_str(what)
        bar.update()

    result = compare(train, models, args.features, args.folds, args.seed, progress)
    bar.close()
    result['test_objects_left_out'] = held_out
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'rankers.json'), 'w') as f:
        json.dump(result, f, indent=1, default=float)
    lines = [f"# Orderings by grouped CV over {len(result['folds'])} object folds "
             f"(`graspq rankers`)", '',
             f"{result['n_tries']} tries, {result['n_clusters']} candidates (clusters) of the "
             f"training objects; the test objects {', '.join(held_out)} are left out. Features: "
             f"{', '.join(result['features'])}.", '',
             '| ordering | top-1 | top-5 | AUC | accuracy | ECE |',
             '| --- | --- | --- | --- | --- | --- |']
    best = sorted(result['orderings'].items(), key=lambda kv: -np.nan_to_num(kv[1]['top1']))
    # ranked by top-1 on the training objects: the held-out test objects never choose
    for name, row in best:
        lines.append(f"| {name} | {row['top1']:.3f} | {row['top5']:.3f} | "
                     f"{_f(row.get('auc'))} | {_f(row.get('accuracy'))} | {_f(row.get('ece'))} |")
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(args.out, 'rankers.md'), 'w') as f:
        f.write(text)
    _plot_rankers(best, os.path.join(args.out, 'rankers.png'))
    print(json.dumps(result, default=float) if args.json else text)
    return 0


def _plot_reliability(points, binary, path):
    """The reliability diagram of the held-out test split (the model card's points)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(4.2, 4.2))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1], color='0.6', lw=1, label='calibrated')
    if points:
        predicted, observed, counts = zip(*points)
        ax.plot(predicted, observed, 'o-', label='held-out objects')
        for x, y, n in points:
            ax.annotate(str(n), (x, y), textcoords='offset points', xytext=(4, -10), fontsize=7)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel('predicted p_success')
    ax.set_ylabel('observed success rate')
    ece, auc = binary.get('ece', float('nan')), binary.get('auc', float('nan'))
    ax.set_title(f'ECE {ece:.3f}, AUC {auc:.3f}')
    ax.legend(loc='upper left', fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def _plot_rankers(rows, path):
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(9, 3.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    x = np.arange(len(rows))
    ax.bar(x - 0.2, [r['top1'] for _, r in rows], 0.4, label='top-1')
    ax.bar(x + 0.2, [r['top5'] for _, r in rows], 0.4, label='top-5')
    ax.set_xticks(x, [name for name, _ in rows], rotation=60, ha='right', fontsize=8)
    ax.set_ylim(0, 1)
    ax.set_ylabel('executed success')
    ax.set_title('Orderings of the candidates of a case (grouped CV over objects)')
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def _f(v):
    return '-' if v is None or v != v else f'{v:.3f}'


def _score(args):
    from graspq_core.learning.persistence import _clean, load_model
    predictor = load_model(args.model)
    table = _load_tries(args.data)
    doc = _clean(predictor.score_table(table))
    if args.json:
        print(json.dumps(doc))
    else:
        print(f'{doc["n"]} tries: binary accuracy {_f(doc["binary"]["accuracy"])} '
              f'(F1 {_f(doc["binary"]["f1"])}, AUC {_f(doc["binary"]["auc"])}), 3-class '
              f'{_f(doc["three_class"]["accuracy"])}, fragile filter '
              f'{_f(doc["fragile_filter"]["accuracy"])}, Robust vs Futile '
              f'{_f(doc["robust_vs_futile"]["accuracy"])}, best single metric '
              f'{doc["best_single_metric"]["name"]} {_f(doc["best_single_metric"]["accuracy"])}')
    return 0


def _report(args):
    from graspq_core.learning import zoo
    from graspq_core.learning.persistence import load_model
    from graspq_core.learning.report import write_report
    from graspq_core.errors import InputError
    table = _load_tries(args.data)
    model = load_model(args.model) if args.model else None
    card_split = (getattr(model, 'card_', None) or {}).get('split') or {}
    # by default, hold out what the model's own evaluation held out
    split = args.split or card_split.get('how') or 'objects'
    seed = args.seed if args.seed is not None else card_split.get('seed', 0)
    classifiers = tuple(args.classifiers.split(',')) if args.classifiers else zoo.CLASSIFIERS
    for name in classifiers:
        if name not in zoo.CLASSIFIERS:
            raise InputError(f'unknown classifier {name!r}; '
                             f'choose from {", ".join(zoo.CLASSIFIERS)}')
    results = write_report(table, args.out, model=model, split=split, seed=seed,
                           classifiers=classifiers, grid=args.grid, n_splits=args.folds)
    if args.json:
        from graspq_core.learning.persistence import _clean
        print(json.dumps(_clean({'out': args.out, 'predictor': results['predictor']['scores'],
                                 'best_single_metric': results['best_single_metric']})))
    else:
        print(f'report written to {args.out}/report.md')
    return 0


def register(subparsers):
    p = subparsers.add_parser('train', help='train the success predictor on try tables')
    p.add_argument('--data', nargs='+', required=True, metavar='DIR',
                   help='dataset directories (with tries.csv) or CSV files')
    p.add_argument('--out', required=True, metavar='MODEL', help='model directory to write')
    p.add_argument('--split', choices=SPLITS, default='objects',
                   help='what the test split holds out (default: objects)')
    p.add_argument('--test-size', type=HELD_OUT_SHARE, default=0.2,
                   help='share held out (default 0.2)')
    p.add_argument('--test-hand', default=None, help="held-out hand for --split hand")
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--classifier', default='auto',
                   help="zoo classifier name or 'auto' (best by grouped CV; default)")
    p.add_argument('--features', default='QM',
                   choices=('QM', 'QMO', 'QMG', 'QMOG', 'QFOG', 'QFOGC'),
                   help='input signal (QFOGC: all metrics, force closure, object, gravity and '
                        'the closure features)')
    p.add_argument('--source', default='try', choices=('try', 'candidate'),
                   help='metrics of the executed grasp (try) or of the candidate')
    p.add_argument('--label-by', default='group_id', choices=('group_id', 'cluster_id'))
    p.add_argument('--grid', default='full', choices=('full', 'small', 'none'))
    p.add_argument('--scoring', default='accuracy', choices=('accuracy', 'roc_auc', 'neg_log_loss'),
                   help='what the classifier search maximises (default accuracy, as the thesis; '
                        'roc_auc for a ranking model: the order of the predictions)')
    p.add_argument('--folds', type=integer(2), default=5,
                   help='grouped CV folds for the search and calibration (default 5)')
    p.add_argument('--calibration', default='sigmoid', choices=('sigmoid', 'isotonic'),
                   help='calibration of the probabilities on held-out groups (isotonic wants '
                        'more than ~1,000 tries per fold)')
    p.add_argument('--refit-all', action='store_true',
                   help='after the held-out evaluation, refit on all data before saving')
    p.add_argument('--json', action='store_true', help='print a JSON document')
    p.set_defaults(func=_train)

    p = subparsers.add_parser(
        'rankers', help='compare orderings of candidates by grouped CV on the training objects',
        description='Score every ordering (zoo classifiers, LightGBM LambdaRank, each single '
                    'metric, the mean normalised metric, random, the ceiling) by top-1 / top-5 '
                    'executed success and AUC, grouped by object, on the training objects of '
                    'graspq train --split objects (its test objects are left out).')
    p.add_argument('--data', nargs='+', required=True, metavar='DIR')
    p.add_argument('--out', required=True, metavar='DIR')
    p.add_argument('--models', default='hgb,hgb_monotone,lambdarank,logreg,knn,tree,mlp,'
                   'naive_bayes,svm,gp',
                   help='comma-separated zoo classifiers and/or lambdarank')
    p.add_argument('--features', default='QFOGC',
                   choices=('QM', 'QMO', 'QMG', 'QMOG', 'QFOG', 'QFOGC'))
    p.add_argument('--folds', type=integer(2), default=5, help='object folds (default 5)')
    p.add_argument('--test-size', type=HELD_OUT_SHARE, default=0.2,
                   help='share of objects graspq train holds out (left out here; default 0.2)')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--json', action='store_true')
    p.set_defaults(func=_rankers)

    p = subparsers.add_parser('score', help='score a trained model on try tables (no retraining)')
    p.add_argument('--model', required=True, metavar='MODEL', help='model directory')
    p.add_argument('--data', nargs='+', required=True, metavar='DIR')
    p.add_argument('--json', action='store_true', help='print a JSON document')
    p.set_defaults(func=_score)

    p = subparsers.add_parser('report', help='markdown + PNG report of try tables (and a model)')
    p.add_argument('--data', nargs='+', required=True, metavar='DIR')
    p.add_argument('--model', default=None, metavar='MODEL')
    p.add_argument('--out', required=True, metavar='DIR', help='report directory')
    p.add_argument('--split', choices=SPLITS, default=None,
                   help="what the test split holds out (default: the model's, else objects)")
    p.add_argument('--seed', type=SEED, default=None, help="default: the model's, else 0")
    p.add_argument('--grid', default='small', choices=('full', 'small', 'none'),
                   help='hyper-parameter grid of every search (default small)')
    p.add_argument('--folds', type=integer(2), default=10,
                   help='CV folds on the training split')
    p.add_argument('--classifiers', default=None,
                   help='comma-separated subset of the seven classifiers (default all)')
    p.add_argument('--json', action='store_true', help='print a JSON summary')
    p.set_defaults(func=_report)
