"""Closing a hand by its rule: staged, torque-limited position motors stepped until they stall.

:func:`close_hand` is the closing model of graspq: the static closure and step 5 of the lift
protocol both call it (docs/hands.md, "Closure").
"""

import numpy as np
import pybullet as pb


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
