"""Loading objects and hands for a request under the node's file policy (shared by the stages)."""

import contextlib
import threading

from graspq_core.errors import InputError
from graspq_nodes import validation as check
from graspq_nodes.spin import declare


@contextlib.contextmanager
def _as_named(real, name):
    """Errors about a file in a data folder name it as the peer did, not by its real path."""
    try:
        yield
    except InputError as exc:
        raise InputError(str(exc).replace(real, name)) from None


class Stage:
    """The file policy of a node and the objects and hands of its requests.

    Built-in objects and hands load by name; meshes and hand folders only from the node's
    ``data_dirs`` (a mesh gets the density ``mesh_density``: requests carry no mass).
    """

    def __init__(self, node, pipeline):
        self.pipeline = pipeline
        self.policy = check.declare_policy(node)
        self.mesh_density = declare(node, 'mesh_density', 1000.0,
                                    'kg/m^3 of meshes loaded from data_dirs (requests send no '
                                    'mass)', read_only=True)
        if not 1.0 <= self.mesh_density <= 25000.0:
            raise InputError('mesh_density must be in [1, 25000] kg/m^3')
        self._meshes = set()
        self._lock = threading.Lock()

    def object(self, name):
        """(key for the pipeline, ObjectModel) of a requested object id."""
        from graspq_core.objects import BUILTINS, load_object
        key = self.policy.object(name)
        if key not in BUILTINS:
            with self._lock:
                if key not in self._meshes:
                    with _as_named(key, name):
                        obj = load_object(key, density=self.mesh_density)
                    # under the name the peer used too: the pipeline never resolves it itself
                    self.pipeline.register_object(key, obj)
                    self.pipeline.register_object(name, obj)
                    self._meshes.add(key)
        return key, self.pipeline.object(key)

    def hand(self, name):
        """(key for the pipeline, HandModel) of a requested hand."""
        from graspq_core.hands import list_hands
        key = self.policy.hand(name)
        with _as_named(key, name):
            hand = self.pipeline.hand(key)
        if key not in list_hands():
            # under the name the peer used (and the hand's own name, which its candidates
            # carry): the pipeline must never resolve such a name against its working directory
            self.pipeline.register_hand(name, hand)
            if hand.name not in list_hands():  # a folder cannot take a built-in's name
                self.pipeline.register_hand(hand.name, hand)
        return key, hand
