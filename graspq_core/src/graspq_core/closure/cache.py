"""Closures kept in memory by a digest of everything a closing reads.

A closing is a pure function of its inputs (``World._restore`` resets what pybullet's saveState
does not hold; ``tests/closure/test_purity.py`` checks it bit for bit), so a closure computed once
can be handed out again for the same inputs. :func:`closure_key` digests them:

* the object: its mesh (vertices and faces), mass and collision settings (the centre of mass,
  inertia, convex parts, collision geometry and stable poses all follow from these);
* the hand: a digest of its description files (:func:`hand_digest`);
* the resting pose index;
* what the closure reads of the candidate: the hand pose (position, quaternion, frame), the
  preshape (joint -> value) and the approach's ``standoff`` and ``support_margin`` (not its id:
  two candidates closing alike share one entry);
* the simulation settings (:func:`graspq_core.simulation.config.load_config`, with overrides);
* a digest of the code that makes a closure (:func:`code_digest`).

:data:`CLOSURES` is the process's cache, shared by
:meth:`graspq_core.ranking.GraspPipeline.evaluate` (the evaluator node's path) and the grasp
tables (:func:`graspq_core.grasp_tables.closures`); at most :data:`MAX_CLOSURES` entries (least
recently used dropped first). Entries are handed out as copies (own ``info`` dict, with
``'cached': True``; the grasp and metrics are shared and must not be changed).
docs/objects-and-candidates.md, "Grasp tables".
"""

import hashlib
import json
import os
import struct
import threading
import weakref
from dataclasses import replace
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from graspq_core.caching import BoundedCache

if TYPE_CHECKING:
    from graspq_core.candidates import Candidate
    from graspq_core.closure.settings import ClosureResult
    from graspq_core.hands.model import HandModel
    from graspq_core.objects.model import ObjectModel

#: Closures kept per process. One entry (contacts, joints, metrics) takes 10-20 kB, so the cache
#: holds at most 40-80 MB: 20 RankGrasps requests of 200 candidates.
MAX_CLOSURES = 4096
#: Source a closure depends on, relative to the package (part of every key and of the grasp
#: tables' keys).
CODE = ('closure', 'simulation', 'hands', 'metrics', 'candidates', 'objects/collision.py',
        'objects/model.py')
_ROOT = Path(__file__).resolve().parent.parent


@lru_cache(maxsize=1)
def code_digest() -> str:
    """A digest of the source files a closure depends on (:data:`CODE`; once per process)."""
    digest = hashlib.sha1()
    for item in CODE:
        path = _ROOT / item
        files = sorted(path.rglob('*.py')) if path.is_dir() else [path]
        for f in files:
            digest.update(str(f.relative_to(_ROOT)).encode())
            digest.update(f.read_bytes())
    return digest.hexdigest()[:12]


@lru_cache(maxsize=256)
def _files_digest(name: str, folder: str, stamps: tuple) -> str:
    digest = hashlib.sha1(name.encode())
    for file in ('hand.yaml', 'hand.urdf'):
        path = Path(folder) / file
        if path.exists():
            digest.update(path.read_bytes())
    return digest.hexdigest()[:12]


def hand_digest(hand: 'HandModel') -> str:
    """A digest of a hand's name and description files (hand.yaml and hand.urdf of its folder);
    the files are read again only when their size or modification time changes."""
    folder = Path(hand.urdf_path).parent
    stamps: list[tuple[int, int] | None] = []
    for file in ('hand.yaml', 'hand.urdf'):
        try:
            st = os.stat(folder / file)
            stamps.append((st.st_size, st.st_mtime_ns))
        except OSError:
            stamps.append(None)
    return _files_digest(hand.name, str(folder), tuple(stamps))


_MESH_KEYS: 'weakref.WeakKeyDictionary[Any, tuple[int, str]]' = weakref.WeakKeyDictionary()
_MESH_LOCK = threading.Lock()


def mesh_digest(obj: 'ObjectModel') -> str:
    """:func:`graspq_core.objects.cache.mesh_key` of an object's mesh, computed once per object
    and mesh (hashing a scan's vertices costs milliseconds)."""
    from graspq_core.objects.cache import mesh_key
    with _MESH_LOCK:
        known = _MESH_KEYS.get(obj)
    if known is not None and known[0] == id(obj.mesh):
        return known[1]
    key = mesh_key(obj.mesh)
    with _MESH_LOCK:
        _MESH_KEYS[obj] = (id(obj.mesh), key)
    return key


def object_digest(obj: 'ObjectModel') -> str:
    """The part of a closure's key that comes from the object: mesh, mass, collision settings."""
    from graspq_core.objects.collision import DEFAULT_SETTINGS
    collision: Any = obj.collision_settings or DEFAULT_SETTINGS
    return f'{mesh_digest(obj)}:{float(obj.mass)!r}:{collision.key()}'


@lru_cache(maxsize=1)
def _default_config_digest() -> str:
    from graspq_core.simulation.config import load_config
    return _digest_json(load_config())


def _digest_json(value: Any) -> str:
    text = json.dumps(value, sort_keys=True, default=repr)
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def config_digest(config: Any = None) -> str:
    """A digest of the simulation settings a closing runs with: ``config`` as
    :func:`graspq_core.closure.closure_world` takes it (None: the defaults, read once per
    process, as the pooled worlds read them once)."""
    if config is None:
        return _default_config_digest()
    if hasattr(config, 'physics'):
        return _digest_json(config)
    from graspq_core.simulation.config import load_config
    return _digest_json(load_config(overrides=config))


def _floats(values) -> bytes:
    return struct.pack(f'<{len(values)}d', *(float(v) for v in values))


def candidate_digest(candidate: 'Candidate') -> bytes:
    """What :func:`graspq_core.closure.close_candidate` reads of a candidate, as bytes."""
    pose = candidate.pose
    approach = getattr(candidate, 'approach', None) or {}
    preshape = sorted((str(k), float(v)) for k, v in (candidate.preshape or {}).items())
    return b'|'.join((
        _floats(pose.position), _floats(pose.quaternion),
        str(getattr(pose, 'frame_id', 'object')).encode(),
        json.dumps(preshape).encode(),
        _floats((float(approach.get('standoff', 0.0)),
                 float(approach.get('support_margin', 0.0) or 0.0)))))


def closure_key(obj: 'ObjectModel', hand: 'HandModel', candidate: 'Candidate',
                orientation_id: int = 0, config: Any = None, metrics: bool = True) -> str:
    """The key of one closing: a digest of every input (see the module docstring).

    Returns
    -------
    str, 32 hex digits
    """
    digest = hashlib.sha1()
    for part in (object_digest(obj), hand_digest(hand), str(int(orientation_id)),
                 config_digest(config), code_digest(), str(bool(metrics))):
        digest.update(part.encode())
        digest.update(b'\0')
    digest.update(candidate_digest(candidate))
    return digest.hexdigest()[:32]


def handed_out(result: 'ClosureResult') -> 'ClosureResult':
    """A copy of a kept closure for a caller (its own ``info``; grasp and metrics shared)."""
    return replace(result, info=dict(result.info))


class ClosureCache:
    """Closures by :func:`closure_key`, at most ``maxsize`` (least recently used dropped first).

    ``hits`` and ``misses`` count the lookups (:meth:`get`) since the cache was made.
    """

    def __init__(self, maxsize: int = MAX_CLOSURES):
        self._items = BoundedCache(maxsize)
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    def __len__(self) -> int:
        with self._lock:
            return len(self._items)

    def get(self, key: str) -> 'ClosureResult | None':
        """A copy of the closure kept under ``key`` (``info['cached']`` True), or None."""
        with self._lock:
            if key not in self._items:
                self.misses += 1
                return None
            self.hits += 1
            found = handed_out(self._items.get(key, None))
        found.info['cached'] = True
        return found

    def put(self, key: str, result: 'ClosureResult') -> None:
        """Keep a closure (a copy of it, so later changes by the caller do not reach it)."""
        kept = handed_out(result)
        kept.info.pop('client', None)    # the pybullet client that closed it means nothing later
        kept.info.pop('cached', None)
        with self._lock:
            if key not in self._items:
                self._items.get(key, lambda: kept)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()

    def _forget(self) -> None:
        # in a forked child: the parent's lock may have been held by one of its other threads
        self._lock = threading.Lock()
        self._items = BoundedCache(self._items.maxsize)
        self.hits = self.misses = 0


#: The process's closures (:class:`ClosureCache`).
CLOSURES = ClosureCache()


def _after_fork():
    global _MESH_LOCK
    CLOSURES._forget()
    _MESH_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_after_fork)


def close_cached(obj: 'ObjectModel', hand: 'HandModel', candidate: 'Candidate',
                 orientation_id: int = 0, cache: 'ClosureCache | None' = None) -> 'ClosureResult':
    """:func:`graspq_core.closure.close_candidate` (default world and settings, metrics on),
    answered from ``cache`` (default :data:`CLOSURES`) when it holds the same closing."""
    from graspq_core.closure.close import close_candidate
    cache = CLOSURES if cache is None else cache
    key = closure_key(obj, hand, candidate, orientation_id)
    found = cache.get(key)
    if found is not None:
        return found
    result = close_candidate(obj, hand, candidate, orientation_id)
    cache.put(key, result)
    return result
