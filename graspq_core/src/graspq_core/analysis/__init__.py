"""Analyses of metric datasets: variability, sensitivity and correlation (thesis chapter 4, 6.2).

The modules are pure numpy / scipy / pandas over tables of metric values; plotting lives in
:mod:`graspq_core.analysis.plots` and the report writer in :mod:`graspq_core.analysis.report`.
"""

from graspq_core.analysis.dataset import METRIC_NAMES, load_metric_table
from graspq_core.analysis.variability import (
    summary_statistics, statistics_by_group, threshold_table, grade_table)
from graspq_core.analysis.distributions import fit_distributions, DEFAULT_FAMILIES
from graspq_core.analysis.correlation import (
    correlation_matrices, correlated_groups, independent_set)
from graspq_core.analysis.perturbation import perturb_pose, pose_distance
from graspq_core.analysis.sensitivity import (
    sensitivity_indices, run_sensitivity, gsi_n_by_group, SensitivityResult,
    SensitivityRun)

__all__ = [
    'METRIC_NAMES', 'load_metric_table',
    'summary_statistics', 'statistics_by_group', 'threshold_table', 'grade_table',
    'fit_distributions', 'DEFAULT_FAMILIES',
    'correlation_matrices', 'correlated_groups', 'independent_set',
    'perturb_pose', 'pose_distance',
    'sensitivity_indices', 'run_sensitivity', 'gsi_n_by_group',
    'SensitivityResult', 'SensitivityRun',
]
