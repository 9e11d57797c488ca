"""Closing a hand by its rule: staged, torque-limited position motors stepped until they stall.

:func:`close_hand` is the closing model of graspq: the static closure and step 5 of the lift
protocol both call it (docs/hands.md, "Closure").
"""

from collections import deque

import numpy as np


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


class Headway:
    """Which closing joints still make headway: for hands whose positions trail the commands.

    A joint counts as moving when, over the last ``window`` steps at an unchanged target
    advance, it advanced by more than half of what its target did; a joint whose advance is
    younger than a window counts as moving (too early to tell). Called once per step by
    :func:`close_hand` as ``hb.moving``.

    Parameters
    ----------
    window : int, steps
    """

    def __init__(self, window):
        self.window = int(window)
        self._history: deque[np.ndarray] = deque(maxlen=self.window + 1)
        self._advance: np.ndarray | None = None
        self._steady: np.ndarray | None = None

    def __call__(self, q, advance):
        """q : (n_joints,) float, measured positions; advance : (n_joints,) float, each joint's
        target advance per step (rad or m). Returns (n_joints,) bool."""
        q, advance = np.asarray(q, float), np.asarray(advance, float)
        before_advance = np.zeros_like(advance) if self._advance is None else self._advance
        steady = np.zeros(len(q), dtype=int) if self._steady is None else self._steady
        self._steady = steady = np.where(np.isclose(advance, before_advance), steady + 1, 0)
        self._advance = advance
        self._history.append(q)
        past = np.array(self._history)
        span = np.minimum(steady, len(past) - 1)
        before = past[len(past) - 1 - span, np.arange(len(q))]
        headway = (q - before) > 0.5 * advance * span
        return (steady < self.window) | headway


def close_hand(hb, q0, settings, trace=None):
    """Close a reset hand by its rule until every motor stalls; pure stepping, no contact reading.

    Parameters
    ----------
    hb : HandBody, already placed and reset to ``q0``. A hand whose positions arrive late
        (a remote controller) may have ``moving(q, advance) -> (n_joints,) bool``: joints
        still advancing, given each joint's target advance per step (rad); those are not
        judged blocked however far they lag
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
        hb.step()
        steps += 1
        if settle >= 0:
            settle -= 1
            if settle < 0:
                break
            continue
        q = hb.positions()
        if trace is not None:
            trace.append((q.copy(), list(stage_of)))
        lagging = (targets - q) > tol
        moving = getattr(hb, 'moving', None)
        if moving is not None:
            # a hand behind a controller reports positions that trail its commands by a
            # round trip that varies with load: a lagging joint that still makes headway is
            # late, not blocked
            lagging &= ~moving(q, np.where(driven, ratio * step_size, 0.0))
        stop = driven & (lagging | ((targets >= upper) & (q >= upper - tol)))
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


def keep_squeezing(mh, closed):
    """Keep every joint the closing rule still drives pushing with its stall torque.

    :func:`close_hand` leaves a stalled joint's target ``lag_tol`` ahead of it. Rigid bodies have
    no pad compliance to store the squeeze: once the object creeps, or a penetration is corrected,
    a joint that caught up with its target holds position with no force, and the grip is gone
    (51 of 81 touching Barrett fingers idle at the lift start when only lagging joints kept
    pushing; docs/fidelity.md). A real hand keeps its grip (the SDH holds its motor current; the
    Barrett's worm gear locks a squeezed, elastic finger), which a target at the joint's limit
    with the stall torque as force limit reproduces. Held joints (the Barrett's proximal after
    breakaway) keep their position hold.

    Parameters
    ----------
    mh : a hand body (``command``, ``upper``), just closed
    closed : dict, :func:`close_hand`'s info ('targets', 'forces': its last command; 'driving')
    """
    targets = np.array(closed['targets'], dtype=float)
    forces = np.array(closed['forces'], dtype=float)
    pushing = np.asarray(closed['driving'], bool)
    targets[pushing] = mh.upper[pushing]
    mh.command(targets, forces)
