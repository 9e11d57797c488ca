"""pybullet clients and scenes for closing hands on fixed objects.

One DIRECT client per process is reused (:func:`get_client`); in it a :class:`Scene` loads each
hand and object mesh once and restores a clean saved state before every closing, which is what
makes closing fast and independent of the order of the candidates.
"""

import os

import numpy as np
import pybullet as pb

from graspq_core.closure.settings import default_settings
from graspq_core.errors import InputError
from graspq_core.hands.bullet import HandBody

_PARK = 50.0  # metres between parked (inactive) bodies so they never touch the active pair
_CLIENT = {'pid': None, 'id': None}
_SCENES = {}


def get_client():
    """The process's pybullet DIRECT client (made on first use; a forked child makes its own)."""
    if _CLIENT['pid'] != os.getpid() or not pb.isConnected(_CLIENT['id']):
        _CLIENT['id'] = pb.connect(pb.DIRECT)
        _CLIENT['pid'] = os.getpid()
    return _CLIENT['id']


class Scene:
    """Bodies loaded in one client: hands by name, object meshes by path; one active pair."""

    def __init__(self, client, settings):
        self.client = client
        self.settings = settings
        self.hands = {}
        self.objects = {}
        # pybullet reuses the id of a disconnected client: a marker body at a position of its own
        # tells whether this scene still lives in the client that has its id
        self._marker_at = (float(np.random.default_rng().uniform(-1e4, -9e3)), 7e3, -7e3)
        self._marker = pb.createMultiBody(baseMass=0.0, basePosition=self._marker_at,
                                          physicsClientId=client)
        self.clean = None  # saveState id of the parked world; reset when bodies are added
        pb.setGravity(0, 0, 0, physicsClientId=client)
        pb.setPhysicsEngineParameter(fixedTimeStep=settings.dt,
                                     numSolverIterations=settings.solver_iterations,
                                     contactBreakingThreshold=0.002,
                                     physicsClientId=client)

    def alive(self):
        """False when the client was disconnected (and its id perhaps reused) since."""
        if not pb.isConnected(self.client):
            return False
        try:
            at = pb.getBasePositionAndOrientation(self._marker, physicsClientId=self.client)[0]
        except pb.error:
            return False
        return np.allclose(at, self._marker_at)

    def hand(self, hand):
        if hand.name not in self.hands:
            self.hands[hand.name] = HandBody(hand, self.client)
            self.clean = None
        return self.hands[hand.name]

    def object(self, obj):
        # the bounded static mesh of objects.collision (the mesh itself when small); objects
        # without one (duck-typed) give their full mesh
        path = str(getattr(obj, 'static_collision_path', None) or obj.collision_path)
        if path not in self.objects:
            if not os.path.isfile(path):
                raise InputError(f'object collision mesh {path} does not exist')
            shape = pb.createCollisionShape(pb.GEOM_MESH, fileName=path,
                                            flags=pb.GEOM_FORCE_CONCAVE_TRIMESH,
                                            physicsClientId=self.client)
            if shape < 0:
                raise InputError(f'pybullet cannot load the mesh {path}')
            visual = pb.createVisualShape(pb.GEOM_MESH, fileName=path,
                                          rgbaColor=[0.85, 0.7, 0.35, 1.0],
                                          physicsClientId=self.client)
            body = pb.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape,
                                      baseVisualShapeIndex=visual, physicsClientId=self.client)
            # pybullet multiplies the two bodies' coefficients: the object carries 1 so that the
            # hand links' coefficient (the thesis mu) is the pair's
            pb.changeDynamics(body, -1, lateralFriction=1.0, restitution=0.0,
                              physicsClientId=self.client)
            self.objects[path] = body
            self.clean = None
        return self.objects[path]

    def activate(self, hand_body, object_body):
        """Reset the world to its clean saved state and bring one object to the origin.

        Every body is parked far from the others in the saved state, which holds no contacts, so
        nothing of a previous closing (cached contacts, solver warm starts, joint velocities)
        reaches the next one: results do not depend on the order of the candidates.
        """
        if self.clean is None:
            k = 1
            for body in [h.body for h in self.hands.values()] + list(self.objects.values()):
                pb.resetBasePositionAndOrientation(body, (_PARK * k, 0, 0), (0, 0, 0, 1),
                                                   physicsClientId=self.client)
                k += 1
            self.clean = pb.saveState(physicsClientId=self.client)
        pb.restoreState(self.clean, physicsClientId=self.client)
        pb.resetBasePositionAndOrientation(object_body, (0, 0, 0), (0, 0, 0, 1),
                                           physicsClientId=self.client)


def get_scene(client=None, settings=None):
    """The :class:`Scene` of ``client`` (default: the process client); ``settings`` only count
    when the scene is first made (default: :func:`~graspq_core.closure.settings.default_settings`)."""
    client = get_client() if client is None else client
    # keyed by process too: a forked child inherits the parent's table but not its clients
    key = (os.getpid(), client)
    if key not in _SCENES or not _SCENES[key].alive():
        _SCENES[key] = Scene(client, settings or default_settings())
    return _SCENES[key]


def release_scene(client):
    """Forget the scene of a client (call before or after ``pybullet.disconnect(client)``)."""
    _SCENES.pop((os.getpid(), client), None)
