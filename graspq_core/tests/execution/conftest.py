"""Fixtures of the execution tests: one world per object variant and hand, shared by a module."""

import pytest

from graspq_core.execution.arm import ArmKinematics
from graspq_core.simulation.world import World
from graspq_core.objects import load_object


class Scene:
    """A world with its kinematics, closed at the end."""

    def __init__(self, object_id, variant='light', hand='barrett', config=None):
        self.obj = load_object(object_id, variant=variant)
        self.world = World.create(self.obj, hand, config)
        self.kin = ArmKinematics(self.world.urdf_path, self.world.cfg.arm)

    def close(self):
        self.world.close()
        self.kin.close()


@pytest.fixture(scope='module')
def scenes():
    """Factory ``scenes(object_id, variant, hand, config)`` caching one Scene per argument set."""
    made = {}

    def get(object_id, variant='light', hand='barrett', config=None):
        key = (object_id, variant, hand, repr(config))
        if key not in made:
            made[key] = Scene(object_id, variant, hand, config)
        return made[key]

    yield get
    for scene in made.values():
        scene.close()
