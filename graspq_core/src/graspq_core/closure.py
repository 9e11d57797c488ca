"""Static closing of a hand on a fixed object in pybullet: the thesis's "candidate grasp".

The object is a static triangle mesh at the world origin (so world frame = object frame); the hand's
base is fixed, its joints reset to the preshape; by default it moves along the candidate's approach
ray until it first touches the object and backs off by the candidate's standoff (OpenRAVE's
grasper, which made the thesis's candidates; ``ClosureSettings.approach='pose'`` uses the pose as
given). The fingers are then closed by the hand's rule (:mod:`graspq_core.hands.rules`) with
position-controlled, torque-limited motors until every motor stalls or reaches its limit. The
contacts give the grasp and its metrics. Conventions: docs/hands.md.

One pybullet DIRECT client per process is reused; hands and object meshes are loaded once per client
and reset for every candidate, which is what makes closing fast.
"""

import os
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb
from scipy.spatial.transform import Rotation

from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.hands.bullet import HandBody
from graspq_core.types import Contact, Grasp, Pose

STATUSES = ('ok', 'in_collision', 'no_contact')
_PARK = 50.0  # metres between parked (inactive) bodies so they never touch the active pair


@dataclass
class ClosureSettings:
    """Simulation settings of the closure.

    dt : float, s, physics time step
    solver_iterations : int
    settle_steps : int, steps simulated after every motor stalled
    max_time : float, s, simulated time cap of one closing
    penetration_tol : float, m, depth beyond which the start pose counts as in collision
    contact_tol : float, m, largest signed distance still read as a contact
    merge_radius : float, m, contacts on one link closer than this are merged into one
    approach : 'contact' | 'pose'. 'contact' (OpenRAVE's grasper, the thesis's generator): the
        hand moves along its approach axis from behind the candidate pose until it first touches
        the object, then backs off by the candidate's standoff; 'pose': the pose is used as given
    retreat : float, m, how far behind the candidate pose the 'contact' approach starts
    speed_scale : float, closing speed as a multiple of the hand's ``closing.speed``. 1 here (the
        real speed, for closing on a free object); the static closure's default scene uses
        :data:`STATIC_SPEED_SCALE`: the object is fixed, so closing is quasi-static and a faster
        close changes little but costs less
    """

    dt: float = 1.0 / 240.0
    solver_iterations: int = 20
    settle_steps: int = 4
    max_time: float = 3.0
    penetration_tol: float = 5e-4
    contact_tol: float = 1e-3
    merge_radius: float = 1e-2
    approach: str = 'contact'
    retreat: float = 0.25
    speed_scale: float = 1.0


@dataclass
class ClosureResult:
    """Outcome of one closing.

    status : 'ok' | 'in_collision' | 'no_contact'
    grasp : types.Grasp (object frame) or None when in collision
    metrics : metrics.MetricResult or None (metrics unavailable, or no grasp)
    steps : int, simulation steps used
    info : dict, e.g. per-motor stage reached and 'timeout'
    """

    status: str
    grasp: Grasp = None
    metrics: object = None
    steps: int = 0
    info: dict = field(default_factory=dict)


STATIC_SPEED_SCALE = 2.0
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
        path = str(obj.collision_path)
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
    when the scene is first made (default: ``ClosureSettings(speed_scale=STATIC_SPEED_SCALE)``)."""
    client = get_client() if client is None else client
    # keyed by process too: a forked child inherits the parent's table but not its clients
    key = (os.getpid(), client)
    if key not in _SCENES or not _SCENES[key].alive():
        _SCENES[key] = Scene(client, settings or ClosureSettings(speed_scale=STATIC_SPEED_SCALE))
    return _SCENES[key]


def release_scene(client):
    """Forget the scene of a client (call before or after ``pybullet.disconnect(client)``)."""
    _SCENES.pop((os.getpid(), client), None)


def _compile_motors(hb):
    col = {n: i for i, n in enumerate(hb.names)}
    motors = []
    for motor in hb.motors:
        stages = []
        for stage in motor['stages']:
            drive = list(stage['drive'])
            nb = stage['next_when_blocked']
            stages.append({
                'drive': np.array([col[n] for n in drive]),
                'ratio': np.array([stage['drive'][n] for n in drive]),
                'torque': np.array([stage['torque'][n] for n in drive]),
                'hold': np.array([col[n] for n in stage['hold']], dtype=int),
                'hold_torque': np.array(list(stage['hold'].values()), dtype=float),
                'next': col[nb] if nb else -1})
        motors.append({'name': motor['name'], 'stages': stages})
    return motors


def close_hand(hb, q0, settings, trace=None):
    """Close a reset hand by its rule until every motor stalls; pure stepping, no contact reading.

    Parameters
    ----------
    hb : HandBody, already placed and reset to ``q0``
    q0 : (n_joints,) float, the start configuration
    settings : ClosureSettings
    trace : list or None, receives ``(q, stages)`` after every step: joint vector and the stage
        index of every motor (for tests of the coupling rules)

    Returns
    -------
    steps : int
    info : dict: 'stages' (name -> stage reached), 'timeout' (bool), 'targets' and 'forces'
        ((n_joints,) float, the last motor command: position targets, torque limits), 'driving'
        ((n_joints,) bool, driven by its motor's last stage, not merely held)
    """
    client = hb.client
    dt = settings.dt
    motors = _compile_motors(hb)
    n = len(q0)
    targets = q0.copy()
    forces = np.full(n, hb.hold_torque)
    # per joint: ratio to its motor's advance in the current stage (0 = not driven), owner motor,
    # and its position when that stage began; the per-step work is then a few array operations
    ratio = np.zeros(n)
    owner = np.zeros(n, dtype=int)
    start = q0.copy()
    advance = np.zeros(len(motors))
    stage_of = [0] * len(motors)
    done = np.zeros(len(motors), dtype=bool)
    for k, motor in enumerate(motors):
        stage = motor['stages'][0]
        forces[stage['drive']] = stage['torque']
        ratio[stage['drive']] = stage['ratio']
        owner[stage['drive']] = k
    step_size = hb.speed * settings.speed_scale * dt
    max_steps = int(settings.max_time / dt)
    upper, tol = hb.upper, hb.lag_tol
    settle = -1
    steps = 0
    while steps < max_steps:
        advance[~done] += step_size
        driven = ratio > 0
        targets[driven] = np.minimum(start[driven] + ratio[driven] * advance[owner[driven]],
                                     upper[driven])
        hb.command(targets, forces)
        pb.stepSimulation(physicsClientId=client)
        steps += 1
        if settle >= 0:
            settle -= 1
            if settle < 0:
                break
            continue
        q = hb.positions()
        if trace is not None:
            trace.append((q.copy(), list(stage_of)))
        stop = driven & (((targets - q) > tol) | ((targets >= upper) & (q >= upper - tol)))
        if stop.any():
            for k in np.unique(owner[stop]):
                motor = motors[k]
                stage = motor['stages'][stage_of[k]]
                idx = stage['drive']
                is_next = idx == stage['next']
                last = stage_of[k] + 1 >= len(motor['stages'])
                ratio[idx] = 0.0
                if stage['next'] >= 0 and stop[idx][is_next].any() and not last:
                    stage_of[k] += 1
                    new = motor['stages'][stage_of[k]]
                    advance[k] = 0.0
                    start[new['drive']] = q[new['drive']]
                    ratio[new['drive']] = new['ratio']
                    owner[new['drive']] = k
                    forces[new['drive']] = new['torque']
                    targets[new['hold']] = q[new['hold']]
                    forces[new['hold']] = new['hold_torque']
                else:
                    # stalled: targets stay ahead of the blocked joints, which keep pushing
                    done[k] = True
        if done.all():
            settle = settings.settle_steps
    driving = np.zeros(n, dtype=bool)
    for k, motor in enumerate(motors):
        driving[motor['stages'][stage_of[k]]['drive']] = True
    info = {'stages': {m['name']: s for m, s in zip(motors, stage_of)},
            'timeout': steps >= max_steps, 'targets': targets.copy(), 'forces': forces.copy(),
            'driving': driving}
    return steps, info


def _read_contacts(hb, object_body, settings):
    raw = pb.getContactPoints(bodyA=hb.body, bodyB=object_body, physicsClientId=hb.client)
    chains = hb.hand.link_chains
    per_link = {}
    for c in raw:
        if c[8] > settings.contact_tol:
            continue
        link = hb.link_names[c[3]]
        per_link.setdefault(link, []).append((np.array(c[6]), -np.array(c[7]), float(c[9])))
    contacts = []
    for link, items in per_link.items():
        # greedy merge: pybullet's manifold gives up to four points per pair, often millimetres apart
        groups = []
        for point, normal, force in items:
            for g in groups:
                if np.linalg.norm(g['points'][0] - point) < settings.merge_radius:
                    g['points'].append(point)
                    g['normals'].append(normal)
                    g['force'] += force
                    break
            else:
                groups.append({'points': [point], 'normals': [normal], 'force': force})
        for g in groups:
            normal = np.mean(g['normals'], axis=0)
            normal /= np.linalg.norm(normal)
            contacts.append(Contact(point=np.mean(g['points'], axis=0), normal=normal, link=link,
                                    joints=tuple(chains.get(link, ())), force=g['force']))
    return contacts


def _metrics(obj, hand, grasp, info):
    try:
        from graspq_core.metrics import evaluate_grasp
    except ImportError:
        return None
    if not grasp.contacts:
        return None
    points = np.array([c.point for c in grasp.contacts])
    normals = np.array([c.normal for c in grasp.contacts])
    try:
        return evaluate_grasp(points, normals, np.asarray(obj.center, dtype=float),
                              float(obj.distance_max), joints=grasp.joints,
                              contact_joints=[c.joints for c in grasp.contacts],
                              area_max=hand.area_max, volume_max=hand.volume_max,
                              friction=float(hand.description.get('friction', 0.4)))
    except InputError as exc:
        # a degenerate contact set must not stop a batch; the grasp is kept, metrics left out
        info['metrics_error'] = str(exc)
        return None


def _palm_inside(obj, hand, position, quat):
    # pybullet's concave meshes are hollow shells: a hand wholly inside touches nothing
    mesh = getattr(obj, 'mesh', None)
    if mesh is None or not mesh.is_watertight:
        return False
    palm = position + hand.palm_offset * Rotation.from_quat(quat).as_matrix()[:, 2]
    return bool(mesh.contains(palm[None, :])[0])


def in_collision(hb, object_body, settings):
    """True when the hand penetrates the object deeper than ``settings.penetration_tol``."""
    close = pb.getClosestPoints(hb.body, object_body, distance=0.0, physicsClientId=hb.client)
    return any(c[8] < -settings.penetration_tol for c in close)


def signed_distance(hb, object_body, horizon):
    """Smallest signed distance hand-object, m (``horizon`` when farther than that)."""
    close = pb.getClosestPoints(hb.body, object_body, distance=horizon, physicsClientId=hb.client)
    return min((c[8] for c in close), default=horizon)


def approach_to_contact(hb, object_body, position, rotation, standoff, settings):
    """Move the hand along its +z axis until it touches the object, then back off.

    The hand starts ``settings.retreat`` behind ``position`` and advances by conservative steps
    (the current clearance, which no translation can undercut), as OpenRAVE's grasper does with
    fixed steps; then it backs off by ``standoff``.

    Parameters
    ----------
    hb : HandBody, already reset to the preshape
    position : (3,) float, m, candidate base position (object frame = world)
    rotation : (3, 3) float, candidate base orientation
    standoff : float, m

    Returns
    -------
    (3,) float, the base position to close from, or None when the hand is never free of the
    object along the ray, or never reaches it.
    """
    quat = Rotation.from_matrix(rotation).as_quat()
    axis = rotation[:, 2]
    t = -settings.retreat
    hb.place(position + t * axis, quat)
    # pybullet returns every triangle within the horizon, so keep it short: far-away queries
    # then find nothing and cost little
    horizon = 0.02
    clearance = signed_distance(hb, object_body, horizon)
    if clearance < 0:
        return None
    touch = 5e-4
    while clearance > touch:
        t += max(clearance - touch / 2, touch / 2)
        if t > settings.retreat:
            return None
        hb.place(position + t * axis, quat)
        clearance = signed_distance(hb, object_body, horizon)
    if clearance < -settings.penetration_tol:
        t -= touch
    return position + (t - standoff) * axis


def close_candidate(obj, hand, candidate, client=None, settings=None, metrics=True):
    """Close a hand on a fixed object from a candidate pose and preshape.

    Parameters
    ----------
    obj : objects.ObjectModel (uses ``collision_path``, ``center``, ``distance_max``)
    hand : HandModel or hand name
    candidate : candidates.Candidate (uses ``pose``, the hand base in the object frame, and
        ``preshape``, joint name -> value; mimic joints follow their leaders)
    client : int or None, pybullet client (default: one DIRECT client per process)
    settings : ClosureSettings or None (only used when the client's scene is first made)
    metrics : bool, compute the metrics (needs graspq_core.metrics)

    Returns
    -------
    ClosureResult
    """
    hand = load_hand(hand)
    scene = get_scene(client, settings)
    settings = scene.settings
    hb = scene.hand(hand)
    body = scene.object(obj)
    scene.activate(hb, body)
    pose = candidate.pose
    if getattr(pose, 'frame_id', 'object') not in ('object', 'world'):
        raise InputError(f'candidate pose must be in the object frame, not {pose.frame_id!r}')
    position = np.asarray(pose.position, dtype=float)
    quat = np.asarray(pose.quaternion, dtype=float)
    config = dict(hand.preshapes[0])
    preshape = dict(candidate.preshape or {})
    for follower, (leader, mult) in hand.mimic.items():
        if leader in preshape and follower not in preshape:
            preshape[follower] = mult * float(preshape[leader])
    config.update(preshape)
    q0 = hb.reset(config)
    if settings.approach == 'contact':
        standoff = float((getattr(candidate, 'approach', None) or {}).get('standoff', 0.0))
        position = approach_to_contact(hb, body, position, Rotation.from_quat(quat).as_matrix(),
                                       standoff, settings)
        if position is None:
            return ClosureResult('in_collision', None, None, 0, {'approach': 'blocked'})
    elif settings.approach != 'pose':
        raise InputError(f"closure approach must be 'contact' or 'pose', not {settings.approach!r}")
    hb.place(position, quat)
    pose_obj = Pose(position.copy(), quat.copy(), 'object')
    if in_collision(hb, body, settings) or _palm_inside(obj, hand, position, quat):
        return ClosureResult('in_collision', None, None, 0, {})
    steps, info = close_hand(hb, q0, settings)
    contacts = _read_contacts(hb, body, settings)
    q = hb.positions()
    # a solver blow-up shows as joints pushed past their limits or absurd contact forces
    info['unstable'] = bool(np.any(q < hb.lower - 0.05) or np.any(q > hb.upper + 0.05)
                            or any(c.force > 1e4 for c in contacts))
    joints, _ = hand.joint_data(hb.body, hb.client, hb.index)
    grasp = Grasp(contacts=contacts, joints=joints, hand_pose=pose_obj,
                  joint_names=tuple(hb.names), joint_positions=q)
    if not contacts:
        return ClosureResult('no_contact', grasp, None, steps, info)
    return ClosureResult('ok', grasp, _metrics(obj, hand, grasp, info) if metrics else None,
                         steps, info)
