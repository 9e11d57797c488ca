"""PNG figures of the hand benchmark and the design sweep (thesis Fig. 6.6, Tables 6.1-6.7 and
6.16-6.19).

Same conventions as :mod:`graspq_core.analysis.plots`: an Agg :class:`Figure` per PNG, path
returned.
"""

import numpy as np
from matplotlib.figure import Figure

from graspq_core.analysis.plots import _finite, _save

#: Fig. 6.6 colours: Robust green, Fragile yellow, Futile red.
CLASS_COLOURS = {'ROBUST': '#2ca02c', 'FRAGILE': '#e6c200', 'FUTILE': '#d62728'}


def class_share_bars(shares, path, title='Predicted grasp classes per hand'):
    """Stacked bars of the Robust / Fragile / Futile shares per hand (like thesis Fig. 6.6).

    Parameters
    ----------
    shares : pandas.DataFrame, index hands, columns ROBUST, FRAGILE, FUTILE (fractions)
    path : str or Path
    """
    fig = Figure(figsize=(max(4.0, 1.1 * len(shares) + 2), 3.6))
    ax = fig.subplots()
    x = np.arange(len(shares))
    bottom = np.zeros(len(shares))
    for name in ('ROBUST', 'FRAGILE', 'FUTILE'):
        heights = np.nan_to_num(shares[name].to_numpy(dtype=float))
        ax.bar(x, heights, 0.6, bottom=bottom, color=CLASS_COLOURS[name], label=name.title())
        for xi, b, h in zip(x, bottom, heights):
            if h >= 0.06:
                ax.text(float(xi), b + h / 2, f'{h:.2f}', ha='center', va='center', fontsize=7)
        bottom += heights
    ax.set_xticks(x)
    ax.set_xticklabels([str(i) for i in shares.index], rotation=20, ha='right', fontsize=7)
    ax.set_ylim(0, 1)
    ax.set_ylabel('share of grasps')
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc='upper left', bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    return _save(fig, path)


def metric_boxes(frame, metric_names, path, by='hand'):
    """Box plots (P10-P90 whiskers, median) of each metric per hand (like Tables 6.1-6.7).

    Parameters
    ----------
    frame : pandas.DataFrame, metric columns plus ``by``
    metric_names : sequence of str
    path : str or Path
    """
    groups = sorted(map(str, frame[by].unique()))
    cols = min(4, len(metric_names))
    rows = int(np.ceil(len(metric_names) / cols))
    fig = Figure(figsize=(3.0 * cols + 0.3 * len(groups), 2.6 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    for k, name in enumerate(metric_names):
        ax = axes[k]
        data = [_finite(frame.loc[frame[by].astype(str) == g, name]) for g in groups]
        keep = [i for i, d in enumerate(data) if d.size]
        if keep:
            ax.boxplot([data[i] for i in keep], positions=[i for i in keep], whis=(10, 90),
                       showfliers=False, widths=0.6)
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels(groups, rotation=30, ha='right', fontsize=6)
        ax.set_xlim(-0.6, len(groups) - 0.4)
        ax.set_title(name, fontsize=9)
        ax.tick_params(axis='y', labelsize=7)
    for ax in axes[len(metric_names):]:
        ax.set_visible(False)
    fig.tight_layout()
    return _save(fig, path)


def sweep_line(values, shares, path, xlabel):
    """Robust / Fragile / Futile share against one design parameter (thesis Tables 6.16-6.19)."""
    fig = Figure(figsize=(5, 3.4))
    ax = fig.subplots()
    order = np.argsort(values)
    x = np.asarray(values, dtype=float)[order]
    for name in ('ROBUST', 'FRAGILE', 'FUTILE'):
        ax.plot(x, shares[name].to_numpy(dtype=float)[order], 'o-', color=CLASS_COLOURS[name],
                label=name.title())
    ax.set_xlabel(xlabel)
    ax.set_ylabel('share of grasps')
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def sweep_heatmap(table, path, title='Robust share'):
    """Heatmap of a share over two design parameters.

    Parameters
    ----------
    table : pandas.DataFrame, index values of parameter 1, columns values of parameter 2
    """
    fig = Figure(figsize=(1.0 * table.shape[1] + 2.5, 0.7 * table.shape[0] + 1.8))
    ax = fig.subplots()
    data = table.to_numpy(dtype=float)
    image = ax.imshow(data, cmap='viridis', origin='lower', aspect='auto')
    for i in range(data.shape[0]):
        for j in range(data.shape[1]):
            if np.isfinite(data[i, j]):
                ax.text(j, i, f'{data[i, j]:.2f}', ha='center', va='center', fontsize=7,
                        color='white' if data[i, j] < np.nanmean(data) else 'black')
    ax.set_xticks(range(table.shape[1]))
    ax.set_xticklabels([f'{v:g}' for v in table.columns], fontsize=7)
    ax.set_yticks(range(table.shape[0]))
    ax.set_yticklabels([f'{v:g}' for v in table.index], fontsize=7)
    ax.set_xlabel(str(table.columns.name))
    ax.set_ylabel(str(table.index.name))
    ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=ax)
    fig.tight_layout()
    return _save(fig, path)
