"""Running clusters in a process: one world (pybullet client) per object variant and hand.

Spawn-safe: the pool's initializer only records the settings; worlds are built on first use and
reused for every later cluster of the same object variant in that process.
"""

import time
import zlib

import numpy as np

from graspq_core import constants
from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.clusters import run_cluster
from graspq_core.execution.config import load_config
from graspq_core.execution.protocol import run_try
from graspq_core.execution.world import World

_STATE = {'worlds': {}, 'settings': None}


def init(settings):
    """Pool initializer; settings : dict with object_spec, hand, config, config_path,
    record_stream."""
    _STATE['settings'] = settings
    _STATE['worlds'] = {}


def get_world(variant):
    """(World, ArmKinematics) of this process for an object variant (built on first use)."""
    if variant not in _STATE['worlds']:
        from graspq_core.objects import load_object
        s = _STATE['settings']
        spec = dict(s['object_spec'])
        if spec.get('mass') is None and spec.get('density') is None:
            spec['variant'] = variant
        obj = load_object(**spec)
        world = World.create(obj, s['hand'], load_config(s.get('config_path'), s.get('config')))
        _STATE['worlds'][variant] = (world, ArmKinematics(world.urdf_path, world.cfg.arm))
    return _STATE['worlds'][variant]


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
