"""The rosbags typestore with the graspq interface types, read from the ``.msg`` files.

The ``.msg`` files of ``graspq_msgs`` are the single source of truth. They are looked up, in order,
in ``$GRASPQ_MSG_DIR``, in the repository that holds this package (``graspq_msgs/msg``) and in the
copy shipped as package data (``graspq_core/data/msg``, kept identical by a test).
"""

import functools
import os
from pathlib import Path
from typing import Any

import numpy as np

from graspq_core.errors import InputError

PACKAGE = 'graspq_msgs'
DATA_MSG_DIR = Path(__file__).resolve().parents[1] / 'data' / 'msg'

# rosbags' numpy dtypes of the primitive ROS types (used for arrays of primitives)
_DTYPES = {
    'bool': np.bool_, 'byte': np.uint8, 'char': np.uint8, 'octet': np.uint8,
    'int8': np.int8, 'uint8': np.uint8, 'int16': np.int16, 'uint16': np.uint16,
    'int32': np.int32, 'uint32': np.uint32, 'int64': np.int64, 'uint64': np.uint64,
    'float32': np.float32, 'float64': np.float64,
}


def repository_msg_dir():
    """The repository's ``graspq_msgs/msg`` directory, or None when not run from a checkout."""
    for parent in Path(__file__).resolve().parents:
        candidate = parent / PACKAGE / 'msg'
        if (candidate / 'ExperimentalGrasp.msg').is_file():
            return candidate
    return None


def msg_dir():
    """The directory the graspq ``.msg`` definitions are read from (see the module docstring)."""
    env = os.environ.get('GRASPQ_MSG_DIR')
    if env:
        if not (Path(env) / 'ExperimentalGrasp.msg').is_file():
            raise InputError(f'GRASPQ_MSG_DIR={env} holds no ExperimentalGrasp.msg')
        return Path(env)
    return repository_msg_dir() or DATA_MSG_DIR


def read_msg_definitions(directory=None):
    """Read every ``.msg`` file of a directory.

    Returns
    -------
    definitions : dict, ``'graspq_msgs/msg/<Name>'`` -> text of the ``.msg`` file
    """
    directory = Path(directory) if directory is not None else msg_dir()
    paths = sorted(directory.glob('*.msg'))
    if not paths:
        raise InputError(f'{directory}: no .msg files')
    return {f'{PACKAGE}/msg/{p.stem}': p.read_text(encoding='utf-8') for p in paths}


@functools.lru_cache(maxsize=4)
def _cached_typestore(directory):
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name, text in read_msg_definitions(directory).items():
        types.update(get_types_from_msg(text, name))
    # all at once: graspq types refer to each other (Contact, QualityMetrics, ...)
    store.register(types)
    return store


def typestore(directory=None):
    """The ROS 2 Jazzy typestore with every ``graspq_msgs`` message registered (cached)."""
    return _cached_typestore(str(Path(directory) if directory is not None else msg_dir()))


def make_message(store, msgtype, values=None):
    """Build a typestore message from a (possibly partial) nested dict.

    Missing fields take their ROS defaults (0, '', False, empty sequences); nested messages may be
    given as dicts, primitive arrays as lists or numpy arrays.

    Parameters
    ----------
    store : rosbags Typestore
    msgtype : str, e.g. ``'geometry_msgs/msg/PoseStamped'``
    values : dict or None, field name -> value

    Returns
    -------
    message : instance of ``store.types[msgtype]``
    """
    if values is not None and not isinstance(values, dict):
        return values  # already a message object
    return _builder(store, msgtype)(values or {})


# (id(store), msgtype) -> (store, build function); the store is kept so that its id stays unique
_BUILDERS: dict[tuple[int, str], Any] = {}


def _builder(store, msgtype):
    key = (id(store), msgtype)
    entry = _BUILDERS.get(key)
    if entry is None:
        entry = _BUILDERS[key] = (store, _compile(store, msgtype))
    return entry[1]


def _compile(store, msgtype):
    # one converter per field, resolved once per type: messages are built by the thousand per try
    try:
        _, fields = store.fielddefs[msgtype]
    except KeyError:
        raise InputError(f'unknown message type {msgtype}') from None
    cls = store.types[msgtype]
    names = frozenset(name for name, _ in fields)
    converters = [(name, _converter(store, desc)) for name, desc in fields]

    def build(values):
        if not names.issuperset(values):
            unknown = sorted(set(values) - names)
            raise InputError(f'{msgtype} has no field(s) {", ".join(unknown)}')
        return cls(**{name: conv(values.get(name)) for name, conv in converters})

    return build


def _converter(store, desc):
    from rosbags.typesys.store import Nodetype

    kind, spec = desc
    if kind == Nodetype.BASE:
        base = spec[0]
        if base == 'string':
            return lambda v: '' if v is None else str(v)
        if base == 'bool':
            return lambda v: False if v is None else bool(v)
        if base in ('float32', 'float64'):
            return lambda v: 0.0 if v is None else float(v)
        return lambda v: 0 if v is None else int(v)
    if kind == Nodetype.NAME:
        return lambda v: make_message(store, spec, v)
    (sub_kind, sub_spec), count = spec
    size = count if kind == Nodetype.ARRAY else 0
    if sub_kind == Nodetype.BASE and sub_spec[0] != 'string':
        dtype = _DTYPES[sub_spec[0]]
        return lambda v: np.zeros(size, dtype=dtype) if v is None else np.asarray(v, dtype=dtype)
    item = _converter(store, (sub_kind, sub_spec))
    return lambda v: [item(None) for _ in range(size)] if v is None else [item(x) for x in v]
