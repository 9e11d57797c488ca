"""Closing a hand on an object in pybullet, and reading its contacts: the one closing model.

* :mod:`.settings` - :class:`ClosureSettings` (from the simulation config), :class:`ClosureResult`
* :mod:`.drive` - :func:`close_hand`: the hand's closing rule stepped until every motor stalls;
  :func:`keep_squeezing`
* :mod:`.contacts` - :func:`read_contacts`, the one contact reader; collision and distance queries
* :mod:`.projection` - contacts moved onto the object's original mesh
* :mod:`.close` - :func:`close_candidate` (the static closure), :func:`close_world_hand` and
  :func:`read_grasp` (step 5 of the protocol uses them too)

Conventions: docs/hands.md, "Closure".
"""

from graspq_core.closure.close import (approach_to_contact, close_candidate, close_world_hand,
                                       closure_world, object_frame_joints, read_grasp)
from graspq_core.closure.contacts import in_collision, read_contacts, signed_distance
from graspq_core.closure.drive import close_hand, keep_squeezing
from graspq_core.closure.settings import STATUSES, ClosureResult, ClosureSettings

__all__ = ['STATUSES', 'ClosureResult', 'ClosureSettings', 'approach_to_contact',
           'close_candidate', 'close_hand', 'close_world_hand', 'closure_world', 'in_collision',
           'keep_squeezing', 'object_frame_joints', 'read_contacts', 'read_grasp',
           'signed_distance']
