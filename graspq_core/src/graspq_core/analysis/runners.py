"""The three analyses end to end: tables, figures, threshold files and ``report.md`` in a folder.

These are what ``graspq analyze ...`` runs; each returns a JSON-ready summary.
"""

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

from graspq_core.analysis import correlation, distributions, plots, variability
from graspq_core.analysis.report import Report
from graspq_core.analysis.sensitivity import gsi_n_by_group
from graspq_core.analysis.threshold_files import write_threshold_files
from graspq_core.analysis.variability import THESIS_TABLE_4_3, metric_columns
from graspq_core.errors import InputError

#: Thesis Table 4.17, GSI_N (%) per metric, for comparison in the sensitivity report.
THESIS_GSI_N = pd.Series([23.19, 30.12, 25.39, 12.76, 33.23, 35.91, 31.76, 27.98, 15.25, 25.88],
                         index=THESIS_TABLE_4_3.index)


def clean(value):
    """Replace NaN / inf by None recursively so the result is strict JSON."""
    if isinstance(value, dict):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


def _present_metrics(frame):
    """Metric columns with at least one finite value."""
    names = [name for name in metric_columns(frame).columns
             if np.isfinite(frame[name].to_numpy(dtype=float)).any()]
    if not names:
        raise InputError('no metric column has a finite value')
    return names


def run_variability(frame, out_dir, families=distributions.DEFAULT_FAMILIES, max_samples=20000,
                    seed=0, by='hand', progress=True):
    """Statistics, distribution fits, threshold files and grades of a metric table (thesis 4.2).

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`graspq_core.analysis.dataset.load_metric_table`.
    out_dir : str or Path
        Report folder.
    families, max_samples, seed
        See :func:`graspq_core.analysis.distributions.fit_distributions`.
    by : str or None
        Also tabulate the statistics per value of this column when present (Tables 6.1-6.7).
    progress : bool

    Returns
    -------
    dict, JSON-ready: statistics, best fits, threshold file paths, report path
    """
    out = Path(out_dir)
    names = _present_metrics(frame)
    report = Report(out, 'Metric variability')
    stats = variability.summary_statistics(frame, names)
    report.text(f'{len(frame)} grasps from {frame["source"].nunique() if "source" in frame else 1}'
                f' table(s). Statistics leave out undefined (NaN) values per metric; std has '
                f'ddof=1; percentiles by linear interpolation.')
    report.heading('Statistics (like thesis Table 4.3)')
    report.table(stats)
    report.csv(stats, 'statistics.csv')
    report.heading('Thesis Table 4.3, for comparison')
    report.table(THESIS_TABLE_4_3.loc[[n for n in names if n in THESIS_TABLE_4_3.index]])

    report.heading('Distribution fits ranked by BIC (thesis 4.2.1)')
    report.text('Four best fits per metric; parameters in scipy order (see docs/analysis.md '
                'for the mapping to the thesis\'s MATLAB parameters).')
    fit_rows, best = [], {}
    for name in tqdm(names, desc='fits', unit='metric', file=sys.stderr,
                     disable=None if progress else True):
        values = frame[name].to_numpy(dtype=float)
        if np.sum(np.isfinite(values)) < 3:
            continue
        fits = distributions.fit_distributions(values, families, max_samples, seed)
        fits.insert(0, 'rank', np.arange(1, len(fits) + 1))
        fits.insert(0, 'metric', name)
        fit_rows.append(fits)
        ok = fits.dropna(subset=['bic'])
        best[name] = ok['family'].iloc[0] if len(ok) else None
        shown = ok.head(4)[['rank', 'family', 'params', 'param_names', 'bic']].copy()
        shown['params'] = [', '.join(f'{n}={v:.4g}' for n, v in zip(names_, p))
                           for p, names_ in zip(shown['params'], shown['param_names'])]
        shown = shown.drop(columns='param_names')
        report.heading(name, level=3)
        report.table(shown, index=False)
        png = plots.histogram_with_fits(values, fits, out / f'hist_{name}.png', title=name)
        report.image(png, f'{name} histogram and best fits')
    if fit_rows:
        table = pd.concat(fit_rows, ignore_index=True)
        table['params'] = table['params'].map(lambda p: '' if p is None else
                                              ' '.join(f'{v:.6g}' for v in p))
        table['param_names'] = table['param_names'].map(' '.join)
        report.csv(table, 'fits.csv', index=False)

    report.heading('Normalisation thresholds (like thesis Table 4.14)')
    thresholds_table = variability.threshold_table(stats)
    report.table(thresholds_table)
    report.csv(thresholds_table, 'thresholds.csv')
    files = write_threshold_files(stats, out)
    report.text('Threshold files: ' + ', '.join(f'[{p.name}]({p.name})' for p in files.values()))
    by_method = {m: variability.thresholds(stats, m) for m in variability.THRESHOLD_METHODS}
    png = plots.normalization_histograms(frame[names], by_method, stats['median'].to_dict(),
                                         out / 'normalizations.png')
    report.image(png, 'normalised values per method, P50 in red (like thesis Fig. 4.13)')

    report.heading('Grades on the percentile normalisation (like thesis Table 4.15)')
    grades = variability.grade_table(stats, 'percentiles')
    report.table(grades)
    report.csv(grades, 'grades.csv')

    groups, group_names = {}, []
    if by and by in frame.columns and frame[by].notna().any():
        report.heading(f'Statistics per {by} (like thesis Tables 6.1-6.7)')
        groups = variability.statistics_by_group(frame, by, names)
        group_names = sorted(map(str, next(iter(groups.values())).index))
        long = pd.concat(groups, names=['metric'])
        report.csv(long, f'statistics_by_{by}.csv')
        for name, table in groups.items():
            report.heading(name, level=3)
            report.table(table)
    path = report.write()
    return clean({'report': str(path), 'n_grasps': int(len(frame)),
                  'statistics': stats.to_dict(orient='index'), 'best_fit': best,
                  'threshold_files': {m: str(p) for m, p in files.items()},
                  'grades_t50': grades['t50'].to_dict(),
                  'groups': group_names})


def run_correlation(frame, out_dir, cut=correlation.DEFAULT_CUT, method='spearman'):
    """Pearson and Spearman matrices, strong groups and the suggested independent set (4.4).

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`graspq_core.analysis.dataset.load_metric_table` (raw values).
    out_dir : str or Path
    cut : float
        ``|rho|`` from which two metrics count as redundant.
    method : {'spearman', 'pearson'}
        Matrix the groups are built from (the thesis favours Spearman: robust to outliers).

    Returns
    -------
    dict, JSON-ready
    """
    if method not in correlation.METHODS:
        raise InputError(f'unknown correlation method {method!r}; use pearson or spearman')
    out = Path(out_dir)
    names = _present_metrics(frame)
    matrices = correlation.correlation_matrices(frame, names)
    report = Report(out, 'Metric correlation')
    report.text(f'{len(frame)} grasps; raw values, pairwise over rows where both metrics are '
                f'defined.')
    for name, corr in matrices.items():
        report.heading(f'{name.capitalize()} correlation (like thesis Table 4.18)')
        report.markdown(correlation.markdown_matrix(corr))
        report.csv(corr, f'{name}.csv')
        png = plots.correlation_heatmap(corr, out / f'{name}.png', f'{name} correlation')
        report.image(png, f'{name} heatmap')
    selected, groups = correlation.independent_set(matrices[method], cut)
    pairs = correlation.strong_pairs(matrices[method], cut)
    report.heading('Redundant metrics')
    report.text(f'Groups: connected components of the pairs with |{method} rho| >= {cut}. '
                'Representative: the member with the largest summed |rho| to the rest of its '
                'group.')
    if len(pairs):
        report.table(pairs, digits=3, index=False)
    report.markdown('\n'.join(f'- {{{", ".join(g)}}}' for g in groups if len(g) > 1)
                    or 'No pair reaches the cut.')
    report.text('Suggested independent set: **' + ', '.join(selected) + '**')
    summary = {'method': method, 'cut': cut, 'groups': groups, 'independent_set': selected,
               'strong_pairs': pairs.to_dict(orient='records')}
    report.json(clean(summary), 'groups.json')
    path = report.write()
    summary.update(report=str(path),
                   matrices={m: c.to_dict() for m, c in matrices.items()})
    return clean(summary)


def write_sensitivity_report(run, out_dir, ranges, medians=None, form='rms', source=''):
    """Tables, plots and ``report.md`` of a sensitivity run (thesis 4.3, Table 6.8).

    Parameters
    ----------
    run : graspq_core.analysis.sensitivity.SensitivityRun
    out_dir : str or Path
    ranges : dict name -> (T_min, T_max)
        Percentile thresholds for GSI_N.
    medians : dict name -> float or None
        P50 for the good / bad split (default: the median of the references).
    form : {'rms', 'literal'}
    source : str
        Where ``ranges`` came from, for the report.

    Returns
    -------
    dict, JSON-ready
    """
    out = Path(out_dir)
    names = list(run.metric_names)
    report = Report(out, 'Metric sensitivity to hand pose errors')
    if len(run.reference_ids) == 0:
        raise InputError('no reference grasp closed in force closure; nothing to analyse')
    result = run.indices(ranges, medians, form=form)
    report.text(f'{len(run.reference_ids)} reference grasps (candidates left out as references: '
                f'{_counts_text(run.skipped_references)}); '
                f'{result.n_variations} variations generated, {result.n_valid} kept '
                f'({100.0 * result.n_valid / max(result.n_variations, 1):.1f} %), discarded: '
                f'{_counts_text(run.discarded)}. sigma form: {form}. Thresholds: {source}.')
    table = pd.DataFrame({'GSI': result.gsi, 'GSI_N %': result.gsi_n,
                          'thesis GSI_N %': THESIS_GSI_N.reindex(names)})
    table.index.name = 'metric'
    report.heading('GSI and GSI_N per metric (like thesis Table 4.17)')
    report.table(table)
    report.csv(table, 'gsi.csv')
    report.heading('GSI_N by good / bad reference and improving / worsening variations')
    report.table(result.split, digits=2)
    report.csv(result.split, 'gsi_split.csv')
    report.image(plots.grouped_bars(result.split, out / 'gsi_split.png', 'GSI_N (%)'),
                 'GSI_N split (like thesis Fig. 4.12a)')
    report.heading('Counts')
    report.table(result.counts)
    report.csv(result.counts, 'counts.csv')
    variation_counts = result.counts.drop(index='references', level=1)
    report.image(plots.grouped_bars(variation_counts, out / 'counts.png', 'variations'),
                 'variation counts (like thesis Fig. 4.12b)')
    per_hand = gsi_n_by_group(run, ranges, 'hand', medians, form)
    report.heading('GSI_N per hand (like thesis Table 6.8)')
    report.table(per_hand, digits=2)
    report.csv(per_hand, 'gsi_by_hand.csv')
    distances, deltas, hands = run.changes()
    spans = np.array([ranges[n][1] - ranges[n][0] for n in names], dtype=float)
    report.heading('Metric change against distance to the reference (like Figs. 4.13-4.31)')
    report.image(plots.change_vs_distance(distances, deltas, spans, names,
                                          out / 'change_vs_distance.png', hands),
                 'change vs distance')
    report.csv(_variation_table(run), 'variations.csv', index=False)
    path = report.write()
    return clean({'report': str(path), 'n_references': len(run.reference_ids),
                  'n_variations': result.n_variations, 'n_valid': result.n_valid,
                  'discarded': run.discarded, 'skipped_references': run.skipped_references,
                  'gsi': result.gsi.to_dict(), 'gsi_n': result.gsi_n.to_dict(),
                  'gsi_n_by_hand': per_hand.to_dict(orient='index')})


def _counts_text(counts):
    text = ', '.join(f'{k} {v}' for k, v in counts.items() if v)
    return text or 'none'


def _variation_table(run):
    """Long table: one row per reference (variation -1) and per kept variation."""
    rows = []
    for j, ref_id in enumerate(run.reference_ids):
        base = dict(reference_id=ref_id, object_id=run.object_ids[j], hand=run.hands[j])
        rows.append(dict(base, variation=-1, distance=0.0,
                         **dict(zip(run.metric_names, run.reference_values[j]))))
        for i, (d, x) in enumerate(zip(run.distances[j], run.variation_values[j])):
            rows.append(dict(base, variation=i, distance=float(d),
                             **dict(zip(run.metric_names, x))))
    return pd.DataFrame(rows)
