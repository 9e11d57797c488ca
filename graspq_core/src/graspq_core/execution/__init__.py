"""Simulated execution of candidates: the thesis's ten-step lift protocol (section 5.5.2).

* :mod:`.robot` - the robot interface the protocol is written against
* :mod:`.sim_robot` - that interface over the simulated world (the default backend)
* :mod:`.world` - the pybullet scene (table, KUKA iiwa, hand on its flange, free object)
* :mod:`.arm` - inverse kinematics, reach check, positioning noise, motions
* :mod:`.feasibility` - step 3: reachable and clear of the table
* :mod:`.protocol` - one try, one function per step, with its score and reason code
* :mod:`.clusters` - tries per cluster and the stopping rule (labels: :mod:`graspq_core.labels`)
* :mod:`.campaign` - selection, parallel clusters, try table and bag

Conventions and defaults: ``docs/execution.md`` and ``config.yaml`` next to this file.
"""

from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.campaign import CampaignSpec, run_campaign
from graspq_core.execution.clusters import StopRule, run_cluster
from graspq_core.simulation.config import load_config
from graspq_core.execution.feasibility import feasible
from graspq_core.execution.handmade import top_down_candidate, upright_orientation
from graspq_core.execution.protocol import REASONS, TryResult, run_protocol, run_try
from graspq_core.execution.robot import Robot
from graspq_core.execution.sim_robot import SimRobot
from graspq_core.simulation.world import World, gravity_in_object

__all__ = ['ArmKinematics', 'CampaignSpec', 'REASONS', 'Robot', 'SimRobot', 'StopRule',
           'TryResult', 'World', 'feasible', 'gravity_in_object', 'load_config', 'run_campaign',
           'run_cluster', 'run_protocol', 'run_try', 'top_down_candidate',
           'upright_orientation']
