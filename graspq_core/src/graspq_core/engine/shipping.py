"""Hands and objects travelling to Ray workers that do not share the driver's files.

A :class:`~graspq_core.hands.model.HandModel` names its URDF by a path on the driver's machine,
an :class:`~graspq_core.objects.model.ObjectModel` may hold paths of its cached collision files.
Registered with Ray (:func:`register`, done by the Ray engine in the driver), they are sent as

* a hand: its fields plus the bytes of every file of its folder (URDF, YAML, meshes), written
  once per machine into ``<graspq cache>/shipped/<digest>/<folder name>/`` on arrival, the
  model's URDF path pointed there;
* an object: its fields without the cached file paths (the worker writes its own collision
  files into its cache from the mesh).

So the models loaded once in the driver reach every worker through Ray's object store by
reference, and a hand folder made on the driver (a design-sweep variant) works on any node.
"""

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

#: a hand folder larger than this is not shipped (bytes)
MAX_HAND_BYTES = 64 * 1024 ** 2
#: an ObjectModel's cached values that name files of the driver's cache (rebuilt on the worker)
_OBJECT_PATHS = ('collision_path', 'convex_parts_path', 'collision')


def hand_files(folder):
    """(digest, {relative path: bytes}) of every file under a hand folder."""
    folder = Path(folder)
    files, size = {}, 0
    for path in sorted(folder.rglob('*')):
        if path.is_file() and '__pycache__' not in path.parts:
            data = path.read_bytes()
            size += len(data)
            if size > MAX_HAND_BYTES:
                raise ValueError(f'hand folder {folder} is larger than {MAX_HAND_BYTES} bytes')
            files[path.relative_to(folder).as_posix()] = data
    digest = hashlib.sha1()
    for name, data in files.items():
        digest.update(name.encode() + b'\0' + hashlib.sha1(data).digest())
    return digest.hexdigest()[:16], files


def materialize(digest, folder_name, files):
    """The folder on this machine holding ``files`` (written once, atomically)."""
    from graspq_core.objects.cache import cache_dir
    root = cache_dir() / 'shipped' / digest
    target = root / folder_name
    if target.is_dir():
        return target
    root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=root, prefix='.tmp-'))
    for name, data in files.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    try:
        os.rename(tmp, target)
    except OSError:              # another worker of this machine was first
        shutil.rmtree(tmp, ignore_errors=True)
    return target


def pack_hand(hand):
    """What travels for a HandModel."""
    folder = Path(hand.urdf_path).parent
    digest, files = hand_files(folder)
    state = dict(hand.__dict__)
    urdf = Path(state.pop('urdf_path')).relative_to(folder).as_posix()
    if urdf not in files:
        raise FileNotFoundError(f'hand {hand.name}: no {hand.urdf_path} to ship')
    return {'digest': digest, 'folder': folder.name, 'files': files, 'urdf': urdf,
            'state': state}


def unpack_hand(packed):
    """The HandModel of :func:`pack_hand`, its URDF in this machine's copy of the folder."""
    from graspq_core.hands.model import HandModel
    folder = materialize(packed['digest'], packed['folder'], packed['files'])
    hand = HandModel.__new__(HandModel)
    hand.__dict__.update(packed['state'])
    hand.urdf_path = folder / packed['urdf']
    return hand


def pack_object(obj):
    """What travels for an ObjectModel: its state without the driver's cache paths."""
    return {k: v for k, v in obj.__dict__.items() if k not in _OBJECT_PATHS}


def unpack_object(state):
    from graspq_core.objects.model import ObjectModel
    obj = ObjectModel.__new__(ObjectModel)
    obj.__dict__.update(state)
    return obj


def register(ray):
    """Register the hand and object serializers with Ray (in the driver)."""
    from graspq_core.hands.model import HandModel
    from graspq_core.objects.model import ObjectModel
    ray.util.register_serializer(HandModel, serializer=pack_hand, deserializer=unpack_hand)
    ray.util.register_serializer(ObjectModel, serializer=pack_object,
                                 deserializer=unpack_object)
