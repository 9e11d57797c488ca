"""Closing a hand on an object in pybullet, and reading its contacts.

* :mod:`.settings` - :class:`ClosureSettings`, :class:`ClosureResult`
* :mod:`.scene` - the process's pybullet client and the scene of loaded hands and meshes
* :mod:`.drive` - :func:`close_hand`: the hand's closing rule stepped until every motor stalls
* :mod:`.contacts` - :func:`read_contacts`, the one contact reader; collision and distance queries
* :mod:`.close` - :func:`close_candidate`: the static closure of a candidate on a fixed object

Conventions: docs/hands.md.
"""

from graspq_core.closure.close import approach_to_contact, close_candidate
from graspq_core.closure.contacts import in_collision, read_contacts, signed_distance
from graspq_core.closure.drive import close_hand
from graspq_core.closure.scene import Scene, get_client, get_scene, release_scene
from graspq_core.closure.settings import (STATIC_SPEED_SCALE, STATUSES, ClosureResult,
                                          ClosureSettings, default_settings)

__all__ = ['STATIC_SPEED_SCALE', 'STATUSES', 'ClosureResult', 'ClosureSettings', 'Scene',
           'approach_to_contact', 'close_candidate', 'close_hand', 'default_settings',
           'get_client', 'get_scene', 'in_collision', 'read_contacts', 'release_scene',
           'signed_distance']
