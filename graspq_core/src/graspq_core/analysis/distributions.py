"""Parametric distribution fits of metric values ranked by BIC (thesis 4.2.1).

Families follow the thesis's list (MATLAB ``fitdist`` names) mapped to :mod:`scipy.stats`:

=====================  ==============  =================================================
family                 scipy           parameters (fixed ones in brackets)
=====================  ==============  =================================================
exponential            expon           scale (= mean mu)                   [loc = 0]
extreme_value          gumbel_l        loc (mu), scale (sigma); the *minimum* extreme
                                       value law of eq. 4.3, as MATLAB's ``ev``
gev                    genextreme      c, loc, scale; note ``c = -k`` (MATLAB's shape k)
generalized_pareto     genpareto       c (= k), scale (sigma)         [loc = theta = min]
normal                 norm            loc (mu), scale (sigma)
rician                 rice            b, scale (sigma); s = nu = b * sigma   [loc = 0]
t_location_scale       t               df (nu), loc (mu), scale (sigma)
=====================  ==============  =================================================

``gumbel_r`` (maximum extreme value) and ``beta`` are available by name but not fitted by
default. Families whose support excludes part of the data (exponential and Rician on negative
values, beta outside [0, 1]) are reported as not applicable. Every parameter counts in BIC,
including the Pareto location taken from the data, so ``BIC = k ln(n) - 2 ln L`` with the
family's full parameter count.
"""

import warnings

import numpy as np
import pandas as pd
from scipy import stats

from graspq_core.errors import InputError

#: name -> (scipy distribution, number of parameters counted in BIC)
FAMILIES = {
    'exponential': (stats.expon, 1),
    'extreme_value': (stats.gumbel_l, 2),
    'gev': (stats.genextreme, 3),
    'generalized_pareto': (stats.genpareto, 3),
    'normal': (stats.norm, 2),
    'rician': (stats.rice, 2),
    't_location_scale': (stats.t, 3),
    'gumbel_r': (stats.gumbel_r, 2),
    'beta': (stats.beta, 2),
}

#: The seven families of the thesis, fitted by default.
DEFAULT_FAMILIES = ('exponential', 'extreme_value', 'gev', 'generalized_pareto', 'normal',
                    'rician', 't_location_scale')


def _fit_one(name, x):
    """MLE parameters (scipy order) of one family, or None if the data fall outside its support."""
    dist, _ = FAMILIES[name]
    if name == 'exponential':
        return None if x.min() < 0 else (0.0, float(x.mean()))   # closed-form MLE
    if name == 'normal':
        return (float(x.mean()), float(x.std()))                 # closed-form MLE
    if name == 'rician':
        if x.min() < 0:
            return None
        return dist.fit(x, floc=0.0)
    if name == 'beta':
        if x.min() < 0 or x.max() > 1:
            return None
        # the open support (0, 1) cannot hold exact zeros or ones: shrink them in by a hair
        eps = 1e-9
        return dist.fit(np.clip(x, eps, 1 - eps), floc=0.0, fscale=1.0)
    if name == 'generalized_pareto':
        # MATLAB fixes theta at the lower bound of the data; the MLE of a free location
        # runs off to the smallest sample anyway
        loc = float(x.min()) - 1e-12 * max(1.0, abs(float(x.min())))
        return dist.fit(x, floc=loc)
    return dist.fit(x)


def _loglik(name, params, x):
    dist, _ = FAMILIES[name]
    if name == 'beta':
        x = np.clip(x, 1e-9, 1 - 1e-9)
    with np.errstate(all='ignore'):
        return float(np.sum(dist.logpdf(x, *params)))


def parameter_names(name):
    """scipy's parameter names of a family, in the order of :func:`fit_distributions` params."""
    dist, _ = FAMILIES[name]
    shapes = [s.strip() for s in dist.shapes.split(',')] if dist.shapes else []
    return shapes + ['loc', 'scale']


def fit_distributions(values, families=DEFAULT_FAMILIES, max_samples=20000, seed=0):
    """Fit each family by maximum likelihood and rank the fits by BIC (best first).

    Parameters
    ----------
    values : (n,) float
        Raw values of one metric; non-finite values are left out.
    families : sequence of str
        Keys of :data:`FAMILIES`.
    max_samples : int or None
        Fit on a seeded random subsample of this size when there are more values (generic
        scipy fits are iterative; a few thousand samples pin the parameters well).
    seed : int
        Seed of the subsample.

    Returns
    -------
    pandas.DataFrame
        One row per family, sorted by ``bic`` (inapplicable or failed fits last, with NaN):
        ``family``, ``scipy`` (distribution name), ``params`` (tuple, scipy order),
        ``param_names`` (tuple), ``loglik``, ``k`` (parameter count), ``n``, ``bic``, ``aic``,
        ``note`` ('' or why the family was not fitted).
    """
    unknown = [f for f in families if f not in FAMILIES]
    if unknown:
        raise InputError(f'unknown distribution family {unknown[0]!r}; use one of '
                         f'{", ".join(FAMILIES)}')
    x = np.asarray(values, dtype=float).ravel()
    x = x[np.isfinite(x)]
    if len(x) < 3:
        raise InputError(f'need at least 3 finite values to fit distributions, got {len(x)}')
    if max_samples is not None and len(x) > max_samples:
        x = np.random.default_rng(seed).choice(x, size=max_samples, replace=False)
    n = len(x)
    rows = []
    for name in families:
        dist, k = FAMILIES[name]
        note, params, loglik = '', None, np.nan
        if np.ptp(x) == 0:
            note = 'constant data'
        else:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter('ignore')
                    params = _fit_one(name, x)
                if params is None:
                    note = 'data outside the support'
                else:
                    params = tuple(float(p) for p in params)
                    loglik = _loglik(name, params, x)
                    if not np.isfinite(loglik):
                        note, loglik = 'non-finite likelihood', np.nan
            except (ValueError, RuntimeError, FloatingPointError, OverflowError) as exc:
                note, params = f'fit failed: {type(exc).__name__}', None
        bic = k * np.log(n) - 2 * loglik
        aic = 2 * k - 2 * loglik
        rows.append(dict(family=name, scipy=dist.name, params=params,
                         param_names=tuple(parameter_names(name)), loglik=loglik, k=k, n=n,
                         bic=bic, aic=aic, note=note))
    table = pd.DataFrame(rows)
    return table.sort_values('bic', na_position='last', kind='stable').reset_index(drop=True)


def pdf(family, params, x):
    """Density of a fitted family.

    Parameters
    ----------
    family : str
        Key of :data:`FAMILIES`.
    params : tuple
        ``params`` of a :func:`fit_distributions` row.
    x : (n,) float

    Returns
    -------
    (n,) float
    """
    dist, _ = FAMILIES[family]
    with np.errstate(all='ignore'):
        return dist.pdf(np.asarray(x, dtype=float), *params)
