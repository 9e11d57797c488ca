"""Simulated execution of candidates: the thesis's ten-step lift protocol (section 5.5.2).

* :mod:`.world` - the pybullet scene (table, KUKA iiwa, hand on its flange, free object)
* :mod:`.arm` - inverse kinematics, reach check, positioning noise, motions
* :mod:`.protocol` - one try, step by step, with its score and reason code
* :mod:`.clusters` - tries per cluster, stopping rule, Robust / Fragile / Futile
* :mod:`.campaign` - selection, parallel clusters, try table and bag

Conventions and defaults: ``docs/execution.md`` and ``config.yaml`` next to this file.
"""

from graspq_core.execution.clusters import (ClusterSummary, StopRule, group_labels, label,
                                            majority, run_cluster, summarize)
from graspq_core.execution.config import load_config
from graspq_core.execution.protocol import REASONS, TryResult, run_try

__all__ = ['ClusterSummary', 'StopRule', 'group_labels', 'label', 'majority', 'run_cluster',
           'summarize', 'load_config', 'REASONS', 'TryResult', 'run_try']
