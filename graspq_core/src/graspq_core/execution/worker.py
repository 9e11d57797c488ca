"""Running clusters in a worker process: one world (pybullet client) per object variant and hand.

Spawn-safe: the pool's initializer only records the settings; worlds are built on first use and
reused for every later cluster of the same object variant in that process. The worlds of a
process live in one bounded cache (:data:`MAX_WORLDS`, least recently used closed first).
"""

import time
import zlib

import numpy as np

from graspq_core import constants
from graspq_core.caching import BoundedCache
from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.clusters import run_cluster
from graspq_core.execution.config import load_config
from graspq_core.execution.protocol import run_try
from graspq_core.execution.world import World

#: Worlds (two pybullet clients each) a process keeps at most.
MAX_WORLDS = 4
_STATE = {'settings': None}


def _close_world(entry):
    world, kin = entry
    world.close()
    kin.close()


_WORLDS = BoundedCache(MAX_WORLDS, on_evict=_close_world)


def init(settings):
    """Pool initializer; settings : dict with object_spec, hand, config, config_path,
    record_stream."""
    _STATE['settings'] = settings
    clear_worlds()


def clear_worlds():
    """Close every cached world of this process."""
    _WORLDS.clear()


def cached_world(object_spec, hand, config=None, config_path=None):
    """(World, ArmKinematics) of this process for an object (load_object keyword arguments) and
    hand, built on first use and kept in the bounded cache."""
    key = (repr(sorted(object_spec.items())), str(hand), repr(config), str(config_path))

    def make():
        from graspq_core.objects import load_object
        world = World.create(load_object(**object_spec), hand, load_config(config_path, config))
        return world, ArmKinematics(world.urdf_path, world.cfg.arm)

    return _WORLDS.get(key, make)


def get_world(variant):
    """(World, ArmKinematics) of this process's campaign (:func:`init`) for an object variant."""
    s = _STATE['settings']
    spec = dict(s['object_spec'])
    if spec.get('mass') is None and spec.get('density') is None:
        spec['variant'] = variant
    return cached_world(spec, s['hand'], s.get('config'), s.get('config_path'))


def try_seed(seed, cluster_id, try_index):
    """A generator seeded by campaign seed, cluster and try: the same try gives the same noise
    whichever process runs it and in whatever order."""
    return np.random.default_rng([int(seed), zlib.crc32(cluster_id.encode()), int(try_index)])


def cluster_ids(candidate_id, orientation_id, variant):
    """(cluster_id, group_id) of a candidate under an orientation and variant (contracts.md)."""
    return (constants.cluster_id(candidate_id, orientation_id, variant),
            constants.group_id(candidate_id))


def run_cluster_task(task):
    """Run one cluster.

    Parameters
    ----------
    task : dict with candidate (Candidate), orientation_id, variant, rule (StopRule), seed

    Returns
    -------
    dict: cluster_id, results (list of TryResult), wall (s)
    """
    start = time.perf_counter()
    world, kin = get_world(task['variant'])
    cand = task['candidate']
    cluster_id, group_id = cluster_ids(cand.id, task['orientation_id'], task['variant'])
    record_stream = bool(_STATE['settings'].get('record_stream', True))

    def one(index):
        ids = {'cluster_id': cluster_id, 'group_id': group_id,
               'try_id': constants.try_id(cluster_id, index)}
        return run_try(world, kin, cand, task['orientation_id'],
                       try_seed(task['seed'], cluster_id, index), index, ids,
                       record_stream=record_stream)

    results = run_cluster(one, task['rule'])
    return {'cluster_id': cluster_id, 'results': results, 'wall': time.perf_counter() - start}
