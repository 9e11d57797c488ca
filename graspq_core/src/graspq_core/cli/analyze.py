"""``graspq analyze variability|correlation|sensitivity``: metric analyses (thesis 4.2-4.4).

Each writes a report folder (``report.md`` with PNGs, CSVs and JSON beside it) under ``--out``.
"""

import json

from graspq_core.cli import object_options
from graspq_core.engine import add_engine_arguments, engine_choice
from graspq_core.errors import GraspqError, InputError
from graspq_core.cli.ranges import COUNT, SEED, SHARE


def _print_summary(args, summary, lines):
    if args.json:
        print(json.dumps(summary, indent=2, allow_nan=False))
    else:
        for line in lines:
            print(line)


def _variability(args):
    from graspq_core.analysis.dataset import load_metric_table
    from graspq_core.analysis.distributions import DEFAULT_FAMILIES
    from graspq_core.analysis.runners import run_variability
    families = tuple(args.families.split(',')) if args.families else DEFAULT_FAMILIES
    frame = load_metric_table(args.data)
    summary = run_variability(frame, args.out, families, args.fit_samples, args.seed, args.by)
    _print_summary(args, summary, [
        f'{summary["n_grasps"]} grasps; best fits: ' +
        ', '.join(f'{k} {v}' for k, v in summary['best_fit'].items()),
        f'report: {summary["report"]}'])
    return 0


def _correlation(args):
    from graspq_core.analysis.dataset import load_metric_table
    from graspq_core.analysis.runners import run_correlation
    frame = load_metric_table(args.data)
    summary = run_correlation(frame, args.out, args.cut, args.method)
    groups = [g for g in summary['groups'] if len(g) > 1]
    _print_summary(args, summary, [
        f'groups (|rho| >= {args.cut:g}): '
        + ('; '.join(', '.join(g) for g in groups) or 'none'),
        'independent set: ' + ', '.join(summary['independent_set']),
        f'report: {summary["report"]}'])
    return 0


def _closure_functions():
    """``(close_candidate, generate_candidates, CandidateParams)`` or a clear error."""
    try:
        from graspq_core.candidates import CandidateParams, generate_candidates
        from graspq_core.closure import close_candidate
    except ImportError as exc:
        raise GraspqError(f'closure is unavailable in this build ({exc}); '
                          'graspq analyze sensitivity needs graspq_core.closure and '
                          'graspq_core.candidates') from None
    try:
        from graspq_core.metrics import evaluate_grasp  # noqa: F401  (closure computes metrics)
    except ImportError as exc:
        raise GraspqError(f'metrics are unavailable in this build ({exc}); graspq analyze '
                          'sensitivity needs graspq_core.metrics.evaluate_grasp') from None
    return close_candidate, generate_candidates, CandidateParams


def _thresholds(args):
    """P10 / P90 ranges and P50 medians: --thresholds file, else the shipped thesis defaults."""
    from graspq_core.analysis.threshold_files import read_threshold_file
    return read_threshold_file(args.thresholds)


def _sensitivity(args):
    import numpy as np
    from graspq_core.analysis.runners import write_sensitivity_report
    from graspq_core.analysis.sensitivity import run_sensitivity
    from graspq_core.hands import load_hand
    close_candidate, generate_candidates, CandidateParams = _closure_functions()
    if args.references < 1 or args.variations < 1:
        raise InputError('--references and --variations must be positive')
    ranges, medians, source = _thresholds(args)
    obj = object_options.load(args)
    hand = load_hand(args.hand)
    candidates = generate_candidates(obj, hand, CandidateParams(sampler='thesis',
        max_candidates=max(args.candidates, args.references)), seed=args.seed)
    if not candidates:
        raise InputError(f'no candidate for {args.hand} on {args.object}')
    # the thesis draws its references at random among the generated candidates
    order = np.random.default_rng(args.seed).permutation(len(candidates))
    run = run_sensitivity(obj, hand, [candidates[i] for i in order], n=args.variations,
                          seed=args.seed, close=close_candidate, max_references=args.references,
                          jobs=args.jobs, engine=engine_choice(args))
    tried = len(run.reference_ids) + sum(run.skipped_references.values())
    if not run.reference_ids:
        raise InputError(f'none of {tried} candidates of {args.hand} on {args.object} closes '
                         'in force closure')
    summary = write_sensitivity_report(run, args.out, ranges, medians, args.form, source)
    summary['references_tried'] = tried
    _print_summary(args, summary, [
        f'{summary["n_references"]} references, {summary["n_valid"]} of '
        f'{summary["n_variations"]} variations kept',
        'GSI_N %: ' + ', '.join(f'{k} {v:.1f}' if v is not None else f'{k} nan'
                                for k, v in summary['gsi_n'].items()),
        f'report: {summary["report"]}'])
    return 0


def register(subparsers):
    parser = subparsers.add_parser('analyze', help='variability, correlation and sensitivity '
                                                   'of the metrics (thesis chapter 4)')
    sub = parser.add_subparsers(dest='analysis', metavar='ANALYSIS', required=True)

    def common(p, data=True):
        if data:
            p.add_argument('--data', required=True,
                           help='directory with candidates.csv and/or tries.csv (all CSVs under '
                                'it are read)')
        p.add_argument('--out', required=True, help='report folder to write')
        p.add_argument('--json', action='store_true', help='print the summary as JSON')

    p = sub.add_parser('variability', help='statistics, PDF fits, thresholds and grades (4.2)')
    common(p)
    p.add_argument('--families', default='',
                   help='comma-separated distribution families (default: the thesis\'s seven)')
    p.add_argument('--fit-samples', type=COUNT, default=20000,
                   help='fit on at most this many values per metric (default 20000)')
    p.add_argument('--seed', type=SEED, default=0, help='seed of the fit subsample')
    p.add_argument('--by', default='hand',
                   help='also tabulate statistics per value of this column (default hand)')
    p.set_defaults(func=_variability)

    p = sub.add_parser('correlation', help='Pearson / Spearman matrices and redundant groups '
                                           '(4.4)')
    common(p)
    p.add_argument('--cut', type=SHARE, default=0.7,
                   help='|rho| from which metrics count as redundant (default 0.7)')
    p.add_argument('--method', choices=('spearman', 'pearson'), default='spearman',
                   help='matrix the groups are built from (default spearman)')
    p.set_defaults(func=_correlation)

    p = sub.add_parser('sensitivity', help='GSI / GSI_N under hand pose errors (4.3)')
    common(p, data=False)
    object_options.add_object_arguments(p)
    p.add_argument('--hand', required=True, help='hand name')
    p.add_argument('--references', type=COUNT, default=20,
                   help='reference grasps in force closure (default 20)')
    p.add_argument('--variations', type=COUNT, default=50,
                   help='pose variations per reference (default 50)')
    p.add_argument('--candidates', type=COUNT, default=200,
                   help='candidates generated to draw the references from (default 200)')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--thresholds', default=None,
                   help='graspq-thresholds/1 file (e.g. thresholds_percentiles.json from analyze '
                        'variability); default: the thesis\'s P10 / P90')
    p.add_argument('--form', choices=('rms', 'literal'), default='rms',
                   help='sigma of a reference: rms (default) or the thesis\'s printed formula')
    add_engine_arguments(p)
    p.set_defaults(func=_sensitivity)
