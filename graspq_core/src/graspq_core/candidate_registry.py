"""Candidates a ranking handed out, by id: what rebuilds each one, whatever generated it.

A candidate id names a candidate only together with how it was generated (sampler, its
parameters, seed, the resting pose it was generated for); a ranking's ids could not be rendered
again by regenerating with other settings. So every ranking that hands candidates out
(:meth:`graspq_core.ranking.GraspPipeline.rank_detailed`, the grasp_ranker node) records here
what rebuilds each: object and hand, the candidate pose in the object frame, preshape, approach
fields, the pose it closed from and the resting pose it was closed in. ``graspq render`` and
``graspq rank --render`` read it first.

Layout: one JSON file per id under ``cache_dir()/handed_out/`` (written atomically: the ranker's
threads and other processes may hand out the same id at once; the last write wins, and an entry
is the same whoever wrote it). Units SI, poses (x, y, z, qx, qy, qz, qw) in the object frame.
"""

import hashlib
import json
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from graspq_core.errors import InputError

#: entry format version (a reader refuses other versions instead of misreading them)
VERSION = 1


def registry_dir() -> Path:
    """The folder of the entries (created if missing)."""
    from graspq_core.objects.cache import cache_dir
    path = cache_dir() / 'handed_out'
    path.mkdir(parents=True, exist_ok=True)
    return path


def _path(candidate_id: str) -> Path:
    if not candidate_id or len(candidate_id) > 256:
        raise InputError(f'candidate id must have 1 to 256 characters, got {len(candidate_id)}')
    # ids are file names when they are plain; anything else is named by its digest
    name = candidate_id if re.fullmatch(r'[A-Za-z0-9_.-]+', candidate_id) \
        and not candidate_id.startswith('.') else \
        'sha1-' + hashlib.sha1(candidate_id.encode()).hexdigest()
    return registry_dir() / f'{name}.json'


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _pose_values(pose) -> list[float]:
    return [float(v) for v in (*pose.position, *pose.quaternion)]


def entry(candidate, object_id: str, hand: str, orientation_id: int,
          closed_from=None) -> dict[str, Any]:
    """The registry entry of a candidates.Candidate handed out for ``object_id`` x ``hand``
    (the names that load them), closed in resting pose ``orientation_id``; ``closed_from``: the
    pose its closure closed from (types.Pose, object frame) or None."""
    return {'version': VERSION, 'id': candidate.id, 'object_id': str(object_id),
            'hand': str(hand), 'pose': _pose_values(candidate.pose),
            'preshape': _plain(candidate.preshape),
            'preshape_index': int(candidate.preshape_index),
            'approach': _plain(candidate.approach or {}),
            'closed_from': None if closed_from is None else _pose_values(closed_from),
            'orientation_id': int(orientation_id)}


def remember(entries: list[dict[str, Any]]) -> int:
    """Write entries (from :func:`entry`); returns how many. Failing to write (a read-only
    cache) raises OSError: callers that hand candidates out go on without it."""
    folder = registry_dir()
    for item in entries:
        path = _path(item['id'])
        fd, tmp = tempfile.mkstemp(dir=folder, prefix='.entry', suffix='.tmp')
        with os.fdopen(fd, 'w') as handle:
            json.dump(item, handle)
        os.replace(tmp, path)
    return len(entries)


def lookup(candidate_id: str) -> dict[str, Any] | None:
    """The entry of a handed-out candidate id, or None when no ranking handed it out here."""
    path = _path(candidate_id)
    try:
        with open(path) as handle:
            item = json.load(handle)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as exc:
        raise InputError(f'registry entry {path} cannot be read: {exc}') from None
    if item.get('version') != VERSION or item.get('id') != candidate_id:
        raise InputError(f'registry entry {path} is not a version {VERSION} entry of '
                         f'{candidate_id!r}')
    return item


def candidate_of(item: dict[str, Any]):
    """The candidates.Candidate an entry rebuilds (its pose in the object frame)."""
    from graspq_core.candidates import Candidate
    from graspq_core.types import Pose
    values = np.asarray(item['pose'], float)
    approach = {k: (np.asarray(v, float) if isinstance(v, list) else v)
                for k, v in item['approach'].items()}
    return Candidate(id=item['id'], object_id=item['object_id'], hand=item['hand'],
                     pose=Pose(values[:3], values[3:], 'object'), preshape=dict(item['preshape']),
                     preshape_index=int(item['preshape_index']), approach=approach)


def closed_from(item: dict[str, Any]):
    """types.Pose (object frame) the entry's closure closed from, or None."""
    from graspq_core.types import Pose
    if item.get('closed_from') is None:
        return None
    values = np.asarray(item['closed_from'], float)
    return Pose(values[:3], values[3:], 'object')


def remember_ranking(object_id: str, hand: str, candidates, ranked, orientation_id: int) -> int:
    """Record what a ranking handed out: ``ranked`` (RankedGrasp list: candidates as executed,
    their closures), each rebuilt from its generated candidate (found by id in ``candidates``).
    Returns the entries written; a cache that cannot be written costs the ids their pictures,
    not the ranking (0)."""
    originals = {c.id: c for c in candidates}
    items = []
    for g in ranked:
        grasp = getattr(g.closure, 'grasp', None)
        items.append(entry(originals.get(g.candidate.id, g.candidate), object_id, hand,
                           orientation_id, getattr(grasp, 'hand_pose', None)))
    try:
        return remember(items)
    except OSError:
        return 0
