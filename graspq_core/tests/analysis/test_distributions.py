import numpy as np
import pytest
from scipy import stats

from graspq_core.analysis.distributions import fit_distributions, pdf
from graspq_core.errors import InputError


def test_normal_fit_recovers_parameters_and_ranks_first():
    x = np.random.default_rng(0).normal(0.47, 0.17, 5000)
    fits = fit_distributions(x)
    assert fits.loc[0, 'family'] == 'normal'
    mu, sigma = fits.loc[0, 'params']
    assert mu == pytest.approx(0.47, abs=0.01)
    assert sigma == pytest.approx(0.17, abs=0.01)


def test_gev_fit_recovers_parameters_and_ranks_first():
    x = stats.genextreme.rvs(-0.2, loc=0.3, scale=0.1, size=5000,
                             random_state=np.random.default_rng(1))
    fits = fit_distributions(x)
    assert fits.loc[0, 'family'] == 'gev'
    c, loc, scale = fits.loc[0, 'params']
    assert c == pytest.approx(-0.2, abs=0.05)
    assert loc == pytest.approx(0.3, abs=0.01)
    assert scale == pytest.approx(0.1, abs=0.01)


def test_minimum_extreme_value_is_the_thesis_extreme_value():
    x = stats.gumbel_l.rvs(loc=0.7, scale=0.16, size=4000, random_state=np.random.default_rng(2))
    fits = fit_distributions(x)
    assert fits.loc[0, 'family'] == 'extreme_value'
    assert fits.loc[0, 'params'][0] == pytest.approx(0.7, abs=0.02)


def test_bic_order_and_support():
    x = np.random.default_rng(3).normal(0.0, 1.0, 800)   # negative values
    fits = fit_distributions(x)
    finite = fits['bic'].dropna().to_numpy()
    assert np.all(np.diff(finite) >= 0)
    skipped = fits.set_index('family').loc[['exponential', 'rician'], 'note']
    assert (skipped == 'data outside the support').all()
    row = fits.loc[0]
    assert row['bic'] == pytest.approx(row['k'] * np.log(row['n']) - 2 * row['loglik'])
    grid = np.linspace(-1, 1, 5)
    assert np.allclose(pdf('normal', row['params'], grid),
                       stats.norm.pdf(grid, *row['params']))


def test_subsample_and_bad_input():
    x = np.random.default_rng(4).exponential(1.0, 3000)
    fits = fit_distributions(x, families=('exponential', 'normal'), max_samples=500)
    assert (fits['n'] == 500).all() and fits.loc[0, 'family'] == 'exponential'
    with pytest.raises(InputError):
        fit_distributions([1.0, np.nan])
    with pytest.raises(InputError):
        fit_distributions(x, families=('cauchy',))
    constant = fit_distributions(np.ones(10), families=('normal',))
    assert constant.loc[0, 'note'] == 'constant data'
