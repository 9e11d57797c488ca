"""Which files a node may load on behalf of a peer: built-ins and the configured data folders.

A request (or a runtime parameter) names a hand, an object or a model. A node loads

- a built-in hand (``graspq hands list``) or object (``graspq objects list``) by name, the shipped
  model by ``''``;
- a hand folder (with ``hand.yaml`` + ``hand.urdf``), a mesh file (OBJ / STL / PLY) or a model
  directory that lies, after resolving symbolic links, inside one of the node's ``data_dirs``
  (a read-only parameter, default none). A relative name is looked up in each data folder.

Anything else is refused with the same message whether or not it exists, so a reply tells a peer
nothing about the file system outside the data folders.
"""

import os

from graspq_core.errors import InputError, UnknownNameError

MAX_NAME = 256
MESH_SUFFIXES = ('.obj', '.stl', '.ply')


def _brief(name, limit=80):
    text = repr(name)
    return text if len(text) <= limit else text[:limit - 4] + "...'"


def _inside(path, folder):
    try:
        return os.path.commonpath([path, folder]) == folder
    except ValueError:
        return False


def check_name(name, what):
    """A request's name field: a string of at most MAX_NAME printable characters."""
    if not isinstance(name, str):
        raise InputError(f'{what} must be a string')
    if len(name) > MAX_NAME:
        raise InputError(f'{what} is longer than {MAX_NAME} characters')
    if any(ord(ch) < 32 for ch in name):
        raise InputError(f'{what} contains control characters')
    return name


class FilePolicy:
    """Resolve names of hands, objects and models under the data-folder policy."""

    def __init__(self, data_dirs=()):
        self.data_dirs = []
        for d in data_dirs or ():
            if not d:
                continue
            real = os.path.realpath(os.path.expanduser(str(d)))
            if not os.path.isdir(real):
                raise InputError(f'data_dirs: {d} is not a folder')
            self.data_dirs.append(real)

    def _find(self, name, kind):
        """The real path of ``name`` inside a data folder when it is a ``kind`` there, or None."""
        if not self.data_dirs or not name:
            return None
        bases = [None] if os.path.isabs(name) else self.data_dirs
        for base in bases:
            real = os.path.realpath(name if base is None else os.path.join(base, name))
            if not any(_inside(real, d) for d in self.data_dirs):
                continue
            if kind == 'dir' and os.path.isdir(real):
                return real
            if kind == 'file' and os.path.isfile(real):
                return real
        return None

    def _where(self):
        return "a folder in this node's data_dirs" if self.data_dirs else \
            'the data_dirs of this node (none are configured)'

    def hand(self, name):
        """A built-in hand name, or the real path of a hand folder in the data folders."""
        from graspq_core.hands import list_hands
        check_name(name, 'hand')
        if not name:
            raise InputError('hand is empty')
        if name in list_hands():
            return name
        found = self._find(name, 'dir')
        if found and os.path.isfile(os.path.join(found, 'hand.yaml')):
            return found
        raise UnknownNameError(f'unknown hand {_brief(name)} (known: {", ".join(list_hands())}; '
                               f'other hands: {self._where()})')

    def object(self, name):
        """A built-in object id, or the real path of a mesh file in the data folders."""
        from graspq_core.objects import BUILTINS
        check_name(name, 'object_id')
        if not name:
            raise InputError('object_id is empty')
        if name in BUILTINS:
            return name
        found = self._find(name, 'file')
        if found and found.lower().endswith(MESH_SUFFIXES):
            return found
        raise UnknownNameError(f'unknown object {_brief(name)}: neither a built-in object '
                               f'(graspq objects list) nor a mesh file in {self._where()}')

    def model(self, path):
        """'' (the shipped model), or the real path of a model directory in the data folders."""
        check_name(path, 'model')
        if not path:
            return ''
        found = self._find(path, 'dir')
        if found:
            return found
        raise UnknownNameError(f'model {_brief(path)} refused: a model must be a directory in '
                               f"{self._where()} (or '' for the shipped model)")
