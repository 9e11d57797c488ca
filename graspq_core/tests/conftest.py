"""Fixtures shared by the core's test folders: simulated worlds (``scenes``) and one local Ray
instance for the Ray engine tests."""

import os
import sys

import pytest

from graspq_core.execution.arm import ArmKinematics
from graspq_core.objects import load_object
from graspq_core.simulation.world import World

TESTS = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope='session')
def ray_instance():
    """A Ray instance of 2 CPUs on this machine (loopback only), started by the tests and stopped
    after them; the engines of the tests join it. Its workers can import ``engine_tasks``."""
    os.environ['RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER'] = '0'   # services on 127.0.0.1 only
    paths = [TESTS] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]
    os.environ['PYTHONPATH'] = os.pathsep.join(paths)       # inherited by the Ray workers
    import ray
    if ray.is_initialized():
        ray.shutdown()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False,
             object_store_memory=256 * 1024 ** 2)
    yield ray
    ray.shutdown()
    sys.modules.pop('engine_tasks', None)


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
