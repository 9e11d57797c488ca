"""PNG figures of the analyses (histograms with fits, heatmaps, sensitivity plots).

Figures are drawn on :class:`matplotlib.figure.Figure` with the Agg canvas directly, so nothing
depends on (or changes) the pyplot backend. Every function writes one PNG and returns its path.
"""

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from graspq_core.analysis import distributions
from graspq_core.metrics.normalization import normalize

DPI = 100


def _save(fig, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


def _finite(values):
    x = np.asarray(values, dtype=float).ravel()
    return x[np.isfinite(x)]


def histogram_with_fits(values, fits, path, title='', n_best=4, bins=60):
    """Histogram of one metric with the densities of its best fits (thesis Figs. 4.3-4.12).

    Parameters
    ----------
    values : (n,) float
    fits : pandas.DataFrame
        Output of :func:`graspq_core.analysis.distributions.fit_distributions`.
    path : str or Path
    n_best : int
        Number of fits drawn, best BIC first.

    The right panel zooms on [min, P90], where most metrics keep their mass.
    """
    x = _finite(values)
    fig = Figure(figsize=(11, 4))
    axes = fig.subplots(1, 2)
    hi_zoom = np.percentile(x, 90) if len(x) else 1.0
    for ax, (lo, hi), label in ((axes[0], (x.min(), x.max()), 'full range'),
                                (axes[1], (x.min(), hi_zoom), 'min - P90')):
        if not hi > lo:
            hi = lo + 1.0
        ax.hist(x[(x >= lo) & (x <= hi)], bins=bins, range=(lo, hi), density=False,
                color='0.75', edgecolor='0.5', label='data')
        # counts -> density of the whole sample, so a fit's pdf can be drawn on the same scale
        width = (hi - lo) / bins
        grid = np.linspace(lo, hi, 400)
        for _, row in fits.dropna(subset=['bic']).head(n_best).iterrows():
            density = distributions.pdf(row['family'], row['params'], grid)
            ax.plot(grid, density * len(x) * width, lw=1.5, label=row['family'])
        ax.set_xlabel('value')
        ax.set_ylabel('grasps per bin')
        ax.set_title(f'{title} ({label})')
        ax.set_xlim(lo, hi)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def normalization_histograms(frame, thresholds_by_method, medians, path, bins=40):
    """Histograms of every metric under each normalisation, P50 in red (thesis Fig. 4.13).

    Parameters
    ----------
    frame : pandas.DataFrame
        Raw metric columns.
    thresholds_by_method : dict method -> dict name -> (T_min, T_max)
    medians : dict name -> float
    path : str or Path
    """
    names = list(frame.columns)
    methods = list(thresholds_by_method)
    fig = Figure(figsize=(3.0 * len(methods), 1.9 * len(names)))
    axes = fig.subplots(len(names), len(methods), squeeze=False)
    for j, method in enumerate(methods):
        for i, name in enumerate(names):
            ax = axes[i, j]
            lo, hi = thresholds_by_method[method].get(name, (np.nan, np.nan))
            q = _finite(normalize(frame[name].to_numpy(), lo, hi))
            if len(q):
                # clip the long tails into the end bins so the [0, 1] body stays readable
                ax.hist(np.clip(q, -0.5, 1.5), bins=bins, range=(-0.5, 1.5), color='0.6')
                ax.axvline(float(normalize(medians[name], lo, hi)), color='red', lw=1)
            ax.set_title(f'{name} {method}', fontsize=8)
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    return _save(fig, path)


def correlation_heatmap(corr, path, title=''):
    """Heatmap of a correlation matrix with the values written in the cells.

    Parameters
    ----------
    corr : pandas.DataFrame, (m, m)
    path : str or Path
    """
    names = list(corr.index)
    values = corr.to_numpy(dtype=float)
    fig = Figure(figsize=(1 + 0.6 * len(names), 0.6 * len(names) + 0.8))
    ax = fig.subplots()
    image = ax.imshow(values, cmap='coolwarm', vmin=-1, vmax=1)
    ax.set_xticks(range(len(names)), names, rotation=45, ha='right')
    ax.set_yticks(range(len(names)), names)
    for i in range(len(names)):
        for j in range(len(names)):
            if np.isfinite(values[i, j]):
                ax.text(j, i, f'{values[i, j]:.2f}', ha='center', va='center', fontsize=7,
                        color='white' if abs(values[i, j]) > 0.6 else 'black')
    fig.colorbar(image, ax=ax, fraction=0.046)
    ax.set_title(title)
    fig.tight_layout()
    return _save(fig, path)


def change_vs_distance(distances, deltas, spans, names, path, groups=None):
    """Metric change of each variation against its distance to the reference (Figs. 4.13-4.31).

    Parameters
    ----------
    distances : (N,) float, metres
    deltas : (N, m) float
        ``x_i - x_0`` per variation and metric.
    spans : (m,) float
        ``T_max - T_min`` per metric; changes are drawn in percent of it.
    names : sequence of m str
    path : str or Path
    groups : (N,) labels or None
        Colour by group (e.g. hand).

    Horizontal lines mark the |change| below which 10 %, 50 % and 90 % of the variations lie.
    """
    distances = np.asarray(distances, dtype=float)
    deltas = np.asarray(deltas, dtype=float).reshape(len(distances), len(names))
    groups = np.asarray(groups if groups is not None else [''] * len(distances), dtype=object)
    cols = min(5, len(names))
    rows = int(np.ceil(len(names) / cols))
    fig = Figure(figsize=(3.2 * cols, 2.8 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    for k, name in enumerate(names):
        ax = axes[k]
        change = 100.0 * deltas[:, k] / spans[k] if spans[k] else deltas[:, k] * np.nan
        ok = np.isfinite(change) & np.isfinite(distances)
        for group in sorted(set(groups[ok])):
            sel = ok & (groups == group)
            ax.scatter(100 * distances[sel], change[sel], s=4, alpha=0.6, label=str(group))
        if not ok.any():
            ax.text(0.5, 0.5, 'no data', ha='center', va='center', transform=ax.transAxes)
        else:
            for q, style in zip(np.percentile(np.abs(change[ok]), [10, 50, 90]),
                                (':', '--', '-')):
                ax.axhline(q, color='k', lw=0.8, ls=style)
                ax.axhline(-q, color='k', lw=0.8, ls=style)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel('distance (cm)', fontsize=8)
        ax.set_ylabel('change (% of P10-P90)', fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[len(names):]:
        ax.set_visible(False)
    if len(set(groups)) > 1:
        axes[0].legend(fontsize=7, markerscale=3)
    fig.tight_layout()
    return _save(fig, path)


def grouped_bars(table, path, ylabel, title=''):
    """Bars per metric for each (reference group, variation group) row (thesis Fig. 4.12).

    Parameters
    ----------
    table : pandas.DataFrame
        Rows: a two-level index (reference group, variation group / kind); columns: metrics.
    path : str or Path
    ylabel : str
    """
    names = list(table.columns)
    cols = min(5, len(names))
    rows = int(np.ceil(len(names) / cols))
    fig = Figure(figsize=(3.2 * cols, 2.6 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    outer = list(dict.fromkeys(table.index.get_level_values(0)))
    inner = list(dict.fromkeys(table.index.get_level_values(1)))
    width = 0.8 / len(inner)
    for k, name in enumerate(names):
        ax = axes[k]
        for i, sub in enumerate(inner):
            heights = [float(table[name].get((grp, sub), np.nan)) for grp in outer]
            ax.bar(np.arange(len(outer)) + (i - (len(inner) - 1) / 2) * width,
                   np.nan_to_num(heights), width, label=sub)
        if not np.isfinite(table[name].to_numpy(dtype=float)).any():
            ax.text(0.5, 0.5, 'no data', ha='center', va='center', transform=ax.transAxes)
        ax.set_xticks(range(len(outer)), outer, fontsize=8)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[len(names):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)
