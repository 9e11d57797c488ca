"""The ten grasp quality metrics of the thesis (section 2.4, Table 2.2), force closure,
normalisation (eq. 4.1) and grades (Table 4.15).

Conventions and the choices between readings of the thesis are in ``docs/metrics.md``.
"""

from graspq_core.metrics.evaluate import (MetricResult, evaluate_batch, evaluate_grasp,
                                         evaluate_input)
from graspq_core.metrics.inputs import GraspInput, check_grasp, grasp_from_json
from graspq_core.metrics.normalization import GRADES, METRIC_NAMES, Normalizer
from graspq_core.metrics.wrench_space import hull_volume, primitive_wrenches

__all__ = ['METRIC_NAMES', 'GRADES', 'MetricResult', 'evaluate_grasp', 'evaluate_batch',
           'evaluate_input', 'GraspInput', 'check_grasp', 'grasp_from_json', 'Normalizer',
           'primitive_wrenches', 'hull_volume']
