"""Running clusters in a worker process: one world (pybullet client) per object variant and hand.

Spawn-safe: the engine's initializer (:func:`init`) only records the settings; worlds are built on
first use and reused for every later cluster of the same object variant in that process (a Ray
actor is such a process, kept for the whole campaign). The worlds of a process live in one
bounded cache (:data:`MAX_WORLDS`, least recently used closed first).

Workers on other machines (the Ray engine) get :func:`portable_settings` instead: the object
variants, the hand and the execution settings loaded once in the driver, so that nothing is
read from the driver's files and nothing is re-read per task.
"""

import time
import zlib
from typing import Any

import numpy as np

from graspq_core import constants
from graspq_core.caching import BoundedCache
from graspq_core.execution.arm import ArmKinematics
from graspq_core.execution.clusters import run_cluster
from graspq_core.simulation.config import load_config
from graspq_core.execution.protocol import run_try
from graspq_core.simulation.world import World

#: Worlds (two pybullet clients each) a process keeps at most.
MAX_WORLDS = 4
#: Run every cluster in a new pybullet world (object, hand and settings still loaded once per
#: process). A world that ran other clusters keeps state that pybullet's saveState / restoreState
#: does not cover, and its next tries differ from those of a new world (measured: every try of a
#: 4-cluster campaign differed between --jobs 1 and --jobs 2). A new world costs about 0.1 s
#: per cluster and makes a cluster's tries depend only on the settings, the candidate, the
#: orientation and the seed: the same on any worker, engine and schedule.
FRESH_WORLD_PER_CLUSTER = True
_STATE: dict[str, Any] = {'settings': None}


def _close_world(entry):
    world, kin = entry
    world.close()
    kin.close()


_WORLDS = BoundedCache(MAX_WORLDS, on_evict=_close_world)


def init(settings):
    """Engine initializer; settings : dict with object_spec, hand (name, folder or HandModel),
    config, config_path, record_stream, and optionally objects (variant -> ObjectModel, see
    :func:`portable_settings`)."""
    _STATE['settings'] = settings
    clear_worlds()


def _plain(value):
    return {k: _plain(v) for k, v in value.items()} if isinstance(value, dict) else value


def portable_settings(settings):
    """``(settings,)`` for workers that do not share this machine's files: the object's
    variants (light and heavy, or the one of a given mass / density) and the hand loaded here,
    the execution settings read here (the ``config_path`` file merged into ``config``)."""
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object
    out = dict(settings)
    spec = dict(out['object_spec'])
    if spec.get('mass') is not None or spec.get('density') is not None:
        out['objects'] = {'custom': load_object(**spec)}
    else:
        out['objects'] = {v: load_object(**{**spec, 'variant': v}) for v in ('light', 'heavy')}
    out['hand'] = load_hand(out['hand'])
    out['config'] = _plain(load_config(out.get('config_path'), out.get('config')))
    out['config_path'] = None
    return (out,)


#: what the Ray engine ships instead of init's arguments (graspq_core.engine.ray)
init.portable = portable_settings  # type: ignore[attr-defined]


def clear_worlds():
    """Close every cached world of this process."""
    _WORLDS.clear()


def _hand_key(hand):
    path = getattr(hand, 'urdf_path', None)
    return str(hand) if path is None else f'{hand.name}@{path}'


def cached_world(object_spec, hand, config=None, config_path=None):
    """(World, ArmKinematics) of this process for an object (load_object keyword arguments, or
    a loaded ObjectModel) and hand, built on first use and kept in the bounded cache."""
    what: object
    if isinstance(object_spec, dict):
        what = repr(sorted(object_spec.items()))
    else:
        what = ('model', object_spec.id, object_spec.variant, id(object_spec))
    key = (what, _hand_key(hand), repr(config), str(config_path))

    def make():
        from graspq_core.objects import load_object
        obj = load_object(**object_spec) if isinstance(object_spec, dict) else object_spec
        world = World.create(obj, hand, load_config(config_path, config))
        return world, ArmKinematics(world.urdf_path, world.cfg.arm)

    return _WORLDS.get(key, make)


def get_world(variant):
    """(World, ArmKinematics) of this process's campaign (:func:`init`) for an object variant."""
    s = _STATE['settings']
    objects = s.get('objects')
    if objects:
        spec = objects[variant]
    else:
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
    cached, kin = get_world(task['variant'])
    world = World.create(cached.obj, cached.hand, cached.cfg) if FRESH_WORLD_PER_CLUSTER \
        else cached
    try:
        return _run_cluster(task, world, kin, start)
    finally:
        if world is not cached:
            world.close()


def _run_cluster(task, world, kin, start):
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
