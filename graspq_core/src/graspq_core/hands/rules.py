"""Closing rules: how a hand's YAML ``closing`` section becomes staged motors.

A *motor* advances a scalar at ``closing.speed`` (joint units per second). Each *stage* of a motor
drives some joints at fixed ratios of that scalar, each with its own torque (or force) limit; a
joint whose position lags its target by more than ``closing.lag_tol`` is *blocked* (it pushes at its
limit and can go no further). A stage ends when its ``next_when_blocked`` joint blocks (the motor
moves on to the next stage) or when any other driven joint blocks or reaches its limit (the motor
stalls). Joints a stage names in ``hold`` keep their position with the given torque.

Rules (``closing.rule``):

``breakaway``
    BarrettHand TorqueSwitch: per finger the distal turns ``ratio`` (1/3) of the proximal until the
    proximal meets ``breakaway_torque``; then the proximal is held and the distal alone closes at
    ``post_ratio`` (4/3) of the motor rate until it stalls at ``distal_torque``.
``independent``
    One motor per joint (Schunk SDH, parallel jaw): each closes until it stalls at its torque.
``coupled``
    Motors that each drive a set of joints at fixed ratios (Schunk SAH / DLR Hand II: the distal
    joint geared 1:1 to the medial); a motor stalls as soon as one of its joints blocks or reaches
    its limit. ``motors: [{name, joints: {joint: [ratio, torque]}}]``.
"""

from graspq_core.errors import InputError


def _breakaway(params):
    motors = []
    for finger in params['fingers']:
        prox, dist = finger['proximal'], finger['distal']
        motors.append({'name': finger.get('name', prox), 'stages': [
            {'drive': {prox: 1.0, dist: float(finger.get('ratio', 1.0 / 3.0))},
             'torque': {prox: float(finger['breakaway_torque']),
                        dist: float(finger['distal_torque'])},
             'hold': {}, 'next_when_blocked': prox},
            {'drive': {dist: float(finger.get('post_ratio', 4.0 / 3.0))},
             'torque': {dist: float(finger['distal_torque'])},
             'hold': {prox: float(finger.get('hold_torque', 10.0))}, 'next_when_blocked': None},
        ]})
    return motors


def _independent(params):
    return [{'name': name, 'stages': [{'drive': {name: 1.0}, 'torque': {name: float(torque)},
                                       'hold': {}, 'next_when_blocked': None}]}
            for name, torque in params['joints'].items()]


def _coupled(params):
    motors = []
    for motor in params['motors']:
        joints = {name: (float(v[0]), float(v[1])) for name, v in motor['joints'].items()}
        motors.append({'name': motor.get('name', next(iter(joints))), 'stages': [
            {'drive': {n: r for n, (r, _) in joints.items()},
             'torque': {n: t for n, (_, t) in joints.items()},
             'hold': {}, 'next_when_blocked': None}]})
    return motors


RULES = {'breakaway': _breakaway, 'independent': _independent, 'coupled': _coupled}


def build_motors(hand):
    """The staged motors of a hand's closing rule.

    Parameters
    ----------
    hand : HandModel

    Returns
    -------
    list of dict: ``name``, ``stages`` (list of dict with ``drive`` joint -> ratio, ``torque``
    joint -> limit, ``hold`` joint -> torque, ``next_when_blocked`` joint or None)
    """
    closing = hand.description['closing']
    rule = closing.get('rule')
    if rule not in RULES:
        raise InputError(f'hand {hand.name}: unknown closing rule {rule!r} '
                         f'(known: {", ".join(sorted(RULES))})')
    try:
        motors = RULES[rule](closing)
    except (KeyError, TypeError) as exc:
        raise InputError(f'hand {hand.name}: closing rule {rule!r} lacks parameter {exc}') from None
    known = set(hand.joint_names)
    for motor in motors:
        for stage in motor['stages']:
            unknown = (set(stage['drive']) | set(stage['hold'])) - known
            if unknown:
                raise InputError(f'hand {hand.name}: closing names unknown joints '
                                 f'{sorted(unknown)}')
    return motors
