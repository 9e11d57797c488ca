"""Pre-grasp shapes of a hand, sized to an object: the table sampler's preshapes.

A hand's ``pregrasp`` section (hand.yaml) names how its fingers open and which way they close:

``flexion``
    joint -> rate: every listed joint moves by ``rate`` per rad of the flexion parameter ``f``,
    e.g. the Barrett's proximal joints at 1 and its distal joints at 1/3 (the breakaway coupling,
    so the pre-grasp is a shape the hand's own closing passes through); ``flexion_range`` bounds
    ``f`` (widest first) and ``flexion_widest`` gives joint values at the widest (default
    ``rate x f`` there: proportional).
``spreads``
    name -> ``joints`` (the spread / rotation joints), ``axis`` (the closing axis, hand frame:
    the direction from one side of the fingers to the other) and ``sides`` (the fingers on either
    side of it). GraspIt's Barrett preshapes: ``opposed`` (two fingers against one), ``circle``
    (60 degrees) and ``T`` (90 degrees); the SDH's parallel, centrical and opposed grips likewise.

The geometry of a shape comes from the hand's own URDF by forward kinematics (a private pybullet
client per hand, made once): the fingertip positions give the ``aperture`` (the distance across
the closing axis between the two sides' fingertips, m) and the ``center`` of the opening, and the
links' bounding boxes the points no part of the hand goes beyond (for the support check). A
shape for an object is the flexion whose aperture is the object's extent plus a clearance on each
side (:meth:`PreGraspFamily.sized`), interpolated on a grid of flexions.

A hand without a ``pregrasp`` section has its thesis preshapes as shapes (not sized).
"""

import threading
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from graspq_core.caching import BoundedCache
from graspq_core.errors import InputError

#: flexion values on which the aperture is tabulated
GRID = 48
_FAMILIES = BoundedCache(8, on_evict=lambda family: family.close())
_LOCK = threading.Lock()


@dataclass(frozen=True)
class PreGrasp:
    """One pre-grasp shape of a hand.

    spread : str, the spread's name ('opposed', 'circle', 'T', or 'preshape<k>')
    joints : dict joint name -> rad (mimic joints follow their leaders when the hand is set)
    flexion : float, rad, the flexion parameter (NaN for a fixed preshape)
    axis : (3,) float, unit, the closing axis in the hand frame
    aperture : float, m, between the fingertips of the two sides along ``axis`` (inf: unknown)
    center : (3,) float, m, the middle of the opening in the hand frame (z = the fingertips')
    corners : (k, 3) float, m, corners of every link's bounding box in the hand frame
    reach : float, m, how far the fingertips are ahead of the hand base along +z
    """

    spread: str
    joints: dict
    flexion: float
    axis: np.ndarray
    aperture: float
    center: np.ndarray
    corners: np.ndarray
    reach: float


class PreGraspFamily:
    """The pre-grasp shapes of one hand (build with :func:`pregrasp_family`)."""

    def __init__(self, hand):
        self.hand = hand
        spec = hand.description.get('pregrasp') or {}
        self.flexion = {str(k): float(v) for k, v in (spec.get('flexion') or {}).items()}
        low, high = spec.get('flexion_range') or (0.0, 0.0)
        self.range = (float(low), float(high))
        # joint values of the widest shape (default rate x the widest flexion: proportional)
        self.widest = {name: float((spec.get('flexion_widest') or {}).get(name, rate * low))
                       for name, rate in self.flexion.items()}
        self.spreads = {}
        for name, s in (spec.get('spreads') or {}).items():
            axis = np.asarray(s['axis'], float)
            self.spreads[str(name)] = {'joints': {str(k): float(v) for k, v in
                                                   (s.get('joints') or {}).items()},
                                       'axis': axis / np.linalg.norm(axis),
                                       'sides': [list(side) for side in s['sides']]}
        unknown = (set(self.flexion) | {j for s in self.spreads.values() for j in s['joints']}) \
            - set(hand.joint_names)
        if unknown:
            raise InputError(f'hand {hand.name}: pregrasp names joints it does not have: '
                             f'{", ".join(sorted(unknown))}')
        self._lock = threading.Lock()   # one pybullet client: one thread at a time
        self._client = pb.connect(pb.DIRECT)
        from graspq_core.hands.bullet import HandBody
        # the shapes of the closure's hand (cylinders as meshes), so that "above the support"
        # is what the closure and the support filter find
        self._body = HandBody(hand, self._client, implicit_cylinder=False)
        self._tables = {}
        self.fixed = [] if self.spreads else [
            self._shape(f'preshape{k}', dict(p), np.nan, np.array([0.0, 1.0, 0.0]), None)
            for k, p in enumerate(hand.preshapes or [{}])]
        for name in self.spreads:
            grid = np.linspace(self.range[0], self.range[1], GRID)
            apertures = np.array([self._at(name, f).aperture for f in grid])
            # past the narrowest opening the fingertips have crossed: not a pre-grasp
            end = int(np.argmin(apertures)) + 1
            self._tables[name] = (grid[:end], apertures[:end])

    @property
    def sized(self):
        """True when the hand's shapes can be sized to an object (it has spreads)."""
        return bool(self.spreads)

    def joints_at(self, spread, flexion):
        """dict joint -> rad of spread ``spread`` at flexion ``flexion`` (clipped to limits)."""
        joints = dict(self.spreads[spread]['joints'])
        for name, rate in self.flexion.items():
            joints[name] = self.widest[name] + rate * (float(flexion) - self.range[0])
        limits = self.hand.limits
        return {k: float(np.clip(v, *limits[k])) for k, v in joints.items()}

    def _at(self, spread, flexion):
        s = self.spreads[spread]
        return self._shape(spread, self.joints_at(spread, flexion), float(flexion), s['axis'],
                           s['sides'])

    def _shape(self, name, joints, flexion, axis, sides):
        """FK of one shape: aperture, centre, link corners, reach."""
        with self._lock:
            return self._measure(name, joints, flexion, axis, sides)

    def _measure(self, name, joints, flexion, axis, sides):
        hb, c = self._body, self._client
        q = {**joints}
        for follower, (leader, mult) in self.hand.mimic.items():
            if leader in q and follower not in q:
                q[follower] = mult * q[leader]
        hb.reset(q)
        index = {name: link for link, name in hb.link_names.items()}
        tips = {}
        for finger, links in self.hand.fingers.items():
            # a tip point, or several (a pad's corners): their middle
            tip = np.asarray(self.hand.description['fingers'][finger].get('tip', (0, 0, 0)),
                             float).reshape(-1, 3).mean(axis=0)
            state = pb.getLinkState(hb.body, index[links[-1]], computeForwardKinematics=True,
                                    physicsClientId=c)
            rotation = np.reshape(pb.getMatrixFromQuaternion(state[5]), (3, 3))
            tips[finger] = np.asarray(state[4]) + rotation @ tip
        corners = []
        for link in range(-1, pb.getNumJoints(hb.body, physicsClientId=c)):
            lo, hi = (np.asarray(v) for v in pb.getAABB(hb.body, link, physicsClientId=c))
            corners += [[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
                        for i in (0, 1) for j in (0, 1) for k in (0, 1)]
        points = np.array(list(tips.values()))
        if sides:
            a = np.mean([tips[f] for f in sides[0]], axis=0)
            b = np.mean([tips[f] for f in sides[1]], axis=0)
            aperture = float(abs((b - a) @ axis))
            center = (a + b) / 2
        else:
            aperture, center = np.inf, points.mean(axis=0)
        return PreGrasp(name, joints, flexion, np.asarray(axis, float), aperture,
                        np.asarray(center, float), np.asarray(corners, float),
                        float(points[:, 2].max()))

    def sized_shape(self, spread, width, clearance):
        """The shape of spread ``spread`` whose aperture is ``width + 2 clearance`` (m), or the
        nearest one the flexion range gives (widest or tightest)."""
        grid, apertures = self._tables[spread]
        target = float(width) + 2.0 * float(clearance)
        # apertures fall as the fingers flex: interpolate on the reversed (rising) table
        flexion = float(np.interp(target, apertures[::-1], grid[::-1]))
        return self._at(spread, flexion)

    def close(self):
        if pb.isConnected(self._client):
            pb.disconnect(self._client)


def pregrasp_family(hand):
    """The :class:`PreGraspFamily` of a hand (made once per hand description and kept)."""
    key = (hand.name, str(hand.urdf_path), repr(sorted((hand.description.get('pregrasp')
                                                        or {}).items())))
    with _LOCK:
        return _FAMILIES.get(key, lambda: PreGraspFamily(hand))
