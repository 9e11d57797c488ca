"""Hand design sweep (thesis 6.5): a grid over design parameters, one hand variant per grid point,
each evaluated like a hand of the benchmark; the best design by Robust share, then by the number
of feasible candidates.

The thesis reads the Robust shares to two decimals and, among designs that tie, prefers the one
with more grasp hypotheses (Table 6.19); :func:`best_design` does the same with ``decimals=2``.
"""

import itertools
import json
from pathlib import Path

import pandas as pd

from graspq_core.errors import InputError


def design_grid(grid):
    """All combinations of parameter values.

    Parameters
    ----------
    grid : list of (name, list of float)

    Returns
    -------
    list of dict name -> value, in grid order (the last parameter varies fastest)
    """
    names = [name for name, _ in grid]
    if len(set(names)) != len(names):
        raise InputError(f'a parameter is given twice: {", ".join(names)}')
    return [dict(zip(names, combo)) for combo in itertools.product(*(v for _, v in grid))]


def best_design(table, decimals=2):
    """Row label of the best design: highest Robust share (rounded), then most feasible grasps.

    Parameters
    ----------
    table : pandas.DataFrame with columns ``robust`` and ``with_contact``
    decimals : int or None, rounding of the Robust share before comparing (None: exact)

    Returns
    -------
    the index label of the best row
    """
    if table.empty or table['robust'].isna().all():
        raise InputError('no design produced a grasp with contact; nothing to compare')
    robust = table['robust'].fillna(-1.0)
    if decimals is not None:
        robust = robust.round(decimals)
    order = pd.DataFrame({'r': robust, 'n': table['with_contact']}).sort_values(
        ['r', 'n'], ascending=False, kind='stable')
    return order.index[0]


def run_sweep(hand, grid, objects, out_dir, candidates=100, seed=0, jobs=None, model=None,
              sensitivity_references=0, sensitivity_variations=20, progress=True, engine=None):
    """Generate the variants of a hand over a grid and benchmark them.

    Parameters
    ----------
    hand : str, base hand name or folder (its YAML must declare the ``parameters``)
    grid : list of (name, list of float), from :func:`graspq_core.hands.variants.parse_range`
    objects, candidates, seed, jobs, model, sensitivity_references, sensitivity_variations,
    progress, engine : as :func:`graspq_core.analysis.hand_benchmark.benchmark_hands`
    out_dir : str or Path; variants go to ``out_dir/variants``

    Returns
    -------
    (designs, result, best) : pandas.DataFrame one row per design (parameter values + the
    benchmark summary), the BenchmarkResult, and the best design's hand name
    """
    from graspq_core.analysis.hand_benchmark import benchmark_hands, resolve_predictor
    from graspq_core.hands import load_hand
    from graspq_core.hands.variants import make_variant

    base = load_hand(hand)
    points = design_grid(grid)
    predictor, source = resolve_predictor(model)   # fail before generating anything
    folders = [make_variant(base, values, Path(out_dir) / 'variants') for values in points]
    result = benchmark_hands([str(f) for f in folders], objects, out_dir, candidates, seed, jobs,
                             predictor, sensitivity_references, sensitivity_variations, progress,
                             engine)
    result.settings['model'] = source
    names = [load_hand(str(f)).name for f in folders]
    params = pd.DataFrame(points, index=pd.Index(names, name='hand'))
    designs = params.join(result.summary)
    best = best_design(designs)
    designs['best'] = designs.index == best
    return designs, result, best


def write_sweep_report(designs, result, best, grid, out_dir, base_name):
    """Table, plot (line for one parameter, heatmap for two) and ``report.md`` of a sweep.

    Returns
    -------
    dict, JSON-ready summary
    """
    from graspq_core.analysis import hand_plots
    from graspq_core.analysis.hand_benchmark import write_benchmark_report
    from graspq_core.analysis.runners import clean
    from graspq_core.analysis.report import Report

    out = Path(out_dir)
    names = [name for name, _ in grid]
    detail = write_benchmark_report(result, out / 'benchmark',
                                    title=f'Benchmark of the {base_name} designs')
    report = Report(out, f'Design sweep of {base_name}')
    listing = '; '.join(n + ' = ' + ', '.join(f'{v:g}' for v in vals) for n, vals in grid)
    chosen = ', '.join(f'{n} = {designs.loc[best, n]:g}' for n in names)
    report.text(f'Parameters: {listing} ({len(designs)} designs). Each design is a generated '
                f'hand folder under `variants/`; every design is evaluated on the same objects '
                f'and candidates '
                f'settings. Best design: highest Robust share (two decimals, as the thesis reads '
                f'its tables), then most grasps with contact (thesis 6.5).')
    report.text(f'**Best design: {best}** ({chosen}; '
                f'Robust {designs.loc[best, "robust"]:.3f}, '
                f'{int(designs.loc[best, "with_contact"])} grasps with contact).')
    if result.settings.get('model_synthetic'):
        report.text('**The predictor was trained on SYNTHETIC data: these shares are not real '
                    'results.**')
    columns = names + ['with_contact', 'force_closure', 'futile', 'fragile', 'robust',
                       'mean_gsi_n', 'best']
    shown = designs[columns].reset_index(drop=True)
    report.heading('Designs (like thesis Tables 6.16-6.19)')
    report.table(shown, digits=3, index=False)
    report.csv(designs, 'designs.csv')
    shares = designs[['robust', 'fragile', 'futile']].rename(columns=str.upper)
    if len(names) == 1:
        png = hand_plots.sweep_line(designs[names[0]].to_numpy(float), shares,
                                    out / 'sweep.png', names[0])
        report.image(png, 'class shares against the parameter')
    elif len(names) == 2:
        heat = designs.pivot_table(index=names[0], columns=names[1], values='robust')
        png = hand_plots.sweep_heatmap(heat, out / 'sweep.png', 'Robust share')
        report.image(png, 'Robust share over the two parameters')
    else:
        shares.index = [str(i) for i in range(len(shares))]
        png = hand_plots.class_share_bars(shares, out / 'sweep.png', 'Designs (row order)')
        report.image(png, 'class shares per design (row numbers of the table)')
    report.text('Per-design statistics, GSI_N and feasibility: '
                '[benchmark/report.md](benchmark/report.md).')
    path = report.write()
    return clean({'report': str(path), 'best': best,
                  'best_values': {n: float(designs.loc[best, n]) for n in names},
                  'designs': json.loads(designs.reset_index().to_json(orient='records')),
                  'benchmark_report': detail['report']})
