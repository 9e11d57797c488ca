"""``graspq bench ros-backend``: the executor's ``ros`` backend against the ``sim`` backend.

The object rests on the table; "rank grasps for object" ranks its candidates as the service does
(:meth:`GraspPipeline.rank_detailed`) and the first ``--grasps`` reachable ones are executed once
each, noise-free (no tracking noise, no arm positioning noise), two ways:

* ``sim``: :func:`graspq_core.execution.protocol.run_protocol` on :class:`SimRobot` in this
  process, the estimate being the true pose;
* ``ros``: an ExecuteGrasp goal to ``grasp_executor`` with ``backend: ros``, which drives
  ``sim_driver`` over JointTrajectory / JointState topics (``graspq up --backend ros`` in a
  namespace of its own, the tracker without noise).

Reports the share of grasps with the same reason code (hence score) both ways, and the wall time
per try of each backend (the ``ros`` backend runs at the driver's real-time factor, the ``sim``
backend as fast as pybullet steps). Writes ``ros_backend_<object>_<hand>.md`` and ``.json``
under ``--out``.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ("the executor's ros backend (real-time sim_driver over topics) against the "
                 'sim backend, noise-free'),
    'leaves_out': ('tracking and positioning noise')}


def add_arguments(p):
    p.add_argument('--object', default='bottle')
    p.add_argument('--hand', default='barrett', help='barrett, sdh, sah or a hand folder')
    p.add_argument('--grasps', type=int, default=10, help='reachable ranked grasps executed')
    p.add_argument('--candidates', type=int, default=80, help='generated before ranking')
    p.add_argument('--seed', type=int, default=3)
    p.add_argument('--noisy-tries', type=int, default=5,
                   help='sim-backend tries per grasp under the default noise, to tell stable '
                        'grasps (all tries alike) from marginal ones')
    p.add_argument('--namespace', default='/graspq_bench_ros')
    p.add_argument('--out', default='bench/ros_backend', help='folder; the files are named '
                   'after the object and hand')


def _ranked(args):
    from graspq_core.learning import load_default_predictor
    from graspq_core.objects import load_object
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    pipeline = GraspPipeline(tables=False)
    with pipeline.reachability(args.object, args.hand) as checker:
        pose = Pose.from_matrix(checker.world.resting_pose(0), 'world')
    mass = load_object(args.object, variant='light').mass
    ranking = pipeline.rank_detailed(args.object, args.hand, load_default_predictor(), 1 << 30,
                                     0.0, args.candidates, args.seed, pose, mass)
    return [g.candidate for g in ranking.ranked][:args.grasps]


def _noisy_rates(args, candidates):
    """Success share of ``--noisy-tries`` sim-backend tries per grasp under the default noise."""
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.execution.protocol import run_try
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    world = World.create(load_object(args.object, variant='light'), args.hand)
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    try:
        return [float(np.mean([run_try(world, kin, c, 0, np.random.default_rng([7, k]), k,
                                       record_stream=False).record.score == 'SUCCESS'
                               for k in range(args.noisy_tries)])) for c in candidates]
    finally:
        kin.close()
        world.close()


def _sim(args, candidates):
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.execution.protocol import run_protocol
    from graspq_core.execution.sim_robot import SimRobot
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    world = World.create(load_object(args.object, variant='light'), args.hand,
                         {'arm': {'noise_position': 0.0, 'noise_orientation': 0.0}})
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    out = []
    try:
        for c in candidates:
            start = time.perf_counter()
            result = run_protocol(SimRobot(world, kin), c, 0, np.random.default_rng(0),
                                  estimate_pose=lambda truth: truth)
            out.append({'reason': result.record.reason, 'score': result.record.score,
                        'wall_s': time.perf_counter() - start, 'robot_s': result.sim_time})
    finally:
        kin.close()
        world.close()
    return out


class _Suite:
    """``graspq up --backend ros`` with the executor and a noise-free tracker."""

    def __init__(self, args, tmp):
        exe = shutil.which('graspq') or os.path.join(os.path.dirname(sys.executable), 'graspq')
        argv = [exe, 'up', '--backend', 'ros', '--namespace', args.namespace,
                '--nodes', 'object_tracker,grasp_executor', '--log-dir', os.path.join(tmp, 'logs'),
                '-p', 'object_tracker:position_noise:=0.0',
                '-p', 'object_tracker:orientation_noise:=0.0',
                '-p', f'grasp_executor:bag_dir:={os.path.join(tmp, "bags")}',
                '-p', f'grasp_executor:object_id:={args.object}',
                '-p', f'grasp_executor:hand:={args.hand}']
        self.log = open(os.path.join(tmp, 'up.log'), 'wb')
        self.proc = subprocess.Popen(argv, stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
        self.log.close()


def _ros(args, candidates, tmp):
    import rclpy
    from rclpy.action import ActionClient
    from rclpy.executors import SingleThreadedExecutor

    from graspq_core.constants import SCORES
    from graspq_core.errors import InputError
    from graspq_msgs.action import ExecuteGrasp
    from graspq_nodes.conversions import candidate_to_msg
    suite = _Suite(args, tmp)
    context = rclpy.Context()
    context.init()
    node = rclpy.create_node('ros_backend_bench', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    client = ActionClient(node, ExecuteGrasp, f'{args.namespace}/execute_grasp')

    def until(predicate, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not predicate():
            executor.spin_once(timeout_sec=0.05)
        return predicate()

    out = []
    try:
        if not until(client.server_is_ready, 120):
            raise InputError('the ros backend suite did not start (see its logs in '
                             f'{tmp}/logs)')
        time.sleep(2.0)   # the tracker's first poses
        for c in candidates:
            goal = ExecuteGrasp.Goal(candidate=candidate_to_msg(c), variant='light',
                                     min_tries=1, max_tries=1)
            start = time.perf_counter()
            sent = client.send_goal_async(goal)
            if not until(sent.done, 30) or not sent.result().accepted:
                raise InputError('the executor did not accept a goal')
            done = sent.result().get_result_async()
            if not until(done.done, 300):
                raise InputError('a goal did not finish in 300 s')
            result = done.result().result
            wall = time.perf_counter() - start
            first = result.tries[0] if result.tries else None
            out.append({'reason': first.reason if first else 'none',
                        'score': SCORES[first.score.value]
                        if first else 'UNKNOWN',
                        'valid_tries': len(result.tries), 'wall_s': wall})
    finally:
        client.destroy()
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        suite.stop()
    return out


def run(args):
    from graspq_core.errors import InputError
    if args.grasps < 1:
        raise InputError('--grasps must be >= 1')
    candidates = _ranked(args)
    if not candidates:
        raise InputError(f'no reachable grasp of {args.object} with {args.hand}')
    tmp = tempfile.mkdtemp(prefix='graspq_bench_ros_')
    sim = _sim(args, candidates)
    ros = _ros(args, candidates, tmp)
    rates = _noisy_rates(args, candidates) if args.noisy_tries > 0 else [float('nan')] * len(sim)
    same = [a['reason'] == b['reason'] for a, b in zip(sim, ros)]
    same_score = [a['score'] == b['score'] for a, b in zip(sim, ros)]
    stable = [r in (0.0, 1.0) for r in rates]
    figures = {
        'object': args.object, 'hand': args.hand, 'grasps': len(candidates),
        'noisy_tries': args.noisy_tries,
        'same_reason_share': float(np.mean(same)),
        'same_score_share': float(np.mean(same_score)),
        'stable_grasps': int(sum(stable)),
        'same_reason_share_stable': float(np.mean([s for s, k in zip(same, stable) if k]))
        if any(stable) else float('nan'),
        'sim_wall_s_per_try': float(np.mean([s['wall_s'] for s in sim])),
        'ros_wall_s_per_goal': float(np.mean([r['wall_s'] for r in ros])),
        'protocol_robot_s_per_try': float(np.mean([s['robot_s'] for s in sim])),
        'tries': [{'candidate_id': c.id, 'sim': s, 'ros': r, 'sim_noisy_success': n}
                  for c, s, r, n in zip(candidates, sim, ros, rates)],
        'logs': tmp}
    figures['ros_over_sim'] = figures['ros_wall_s_per_goal'] / figures['sim_wall_s_per_try']
    os.makedirs(args.out, exist_ok=True)
    stem = f'ros_backend_{args.object}_{os.path.basename(args.hand)}'
    with open(os.path.join(args.out, stem + '.json'), 'w') as f:
        json.dump(figures, f, indent=1, default=float)
    text = _markdown(figures)
    with open(os.path.join(args.out, stem + '.md'), 'w') as f:
        f.write(text)
    print(json.dumps({k: v for k, v in figures.items() if k != 'tries'}, default=float)
          if getattr(args, 'json', False) else text)
    return 0


def _markdown(f):
    lines = ['# The ros backend against the sim backend (`graspq bench ros-backend`)', '',
             f"{f['grasps']} reachable ranked grasps of {f['object']} with {f['hand']}, one "
             'noise-free try each on both backends.', '',
             f"Same reason code: {f['same_reason_share']:.0%}; same score: "
             f"{f['same_score_share']:.0%}; same reason on the {f['stable_grasps']} stable grasps "
             f"(the sim backend's {f['noisy_tries']} noisy tries all alike): "
             f"{f['same_reason_share_stable']:.0%}. Wall time: sim "
             f"{f['sim_wall_s_per_try']:.2f} s per try; ros {f['ros_wall_s_per_goal']:.1f} s per "
             f"goal ({f['ros_over_sim']:.1f}x; the protocol itself lasts "
             f"{f['protocol_robot_s_per_try']:.1f} s of robot time, which the ros backend spends "
             'in real time).', '',
             '| candidate | sim | ros | sim success under noise | ros goal, s |',
             '| --- | --- | --- | --- | --- |']
    for t in f['tries']:
        lines.append(f"| {t['candidate_id']} | {t['sim']['reason']} | {t['ros']['reason']} | "
                     f"{t['sim_noisy_success']:.0%} | {t['ros']['wall_s']:.1f} |")
    return '\n'.join(lines) + '\n'
