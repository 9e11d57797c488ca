"""``graspq bench rank``: RankGrasps through the ROS services against the same ranking in process
(needs ROS: run it from ``source env.sh``). Target (P4): service / in process <= 1.10.

Both paths rank the same request at the same explicit object pose (the executor's resting pose 0
of the object, in ``world``): the service path is ``/graspq/rank_grasps`` of a suite started
here (`graspq up`: generator, evaluator and predictor nodes, the ranker calling them); the
in-process path is :meth:`graspq_core.ranking.GraspPipeline.rank` (what ``graspq rank`` runs). One
warm-up call of each (objects, hands, worlds, arm checkers, grasp tables and closures made;
reported as ``first call``), then ``--repeat`` calls of each, interleaved (a burst of load on a
shared machine hits both), median kept, and the CPU time per call (all node processes; this
process for the in-process path), the steadier figure on a loaded machine; one more service
call after a pause longer than the ranker keeps idle stage clients (``service_after_pause_s``:
what a user asking now and then waits). The breakdown calls each stage
service once more with the requests the ranker sends and times the round trip, and times the
ranker's own work (the arm's checks) in process.

Leaves out: the suite's start-up, the first call and the call after a pause (reported apart), the
markers' consumers (none run), the tracker (the pose is explicit).
"""

import json
import os
import statistics
import threading
import time

TARGET = 1.10


def add_arguments(p):
    p.add_argument('--object', default='bottle')
    p.add_argument('--hand', default='barrett')
    p.add_argument('--candidates', type=int, default=200)
    p.add_argument('--repeat', type=int, default=5)
    p.add_argument('--model', default='', help="model directory ('' = shipped default)")


def _resting_pose(object_id, hand):
    """The executor's resting pose 0 of the object (world frame), as types.Pose."""
    from graspq_core.objects import load_object
    from graspq_core.simulation.world import World
    from graspq_core.types import Pose
    world = World.create(load_object(object_id, variant='light'), hand)
    try:
        return Pose.from_matrix(world.resting_pose(0), 'world')
    finally:
        world.close()


def run(args):
    import rclpy
    from geometry_msgs.msg import Vector3
    from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps, RankGrasps
    from rclpy.executors import MultiThreadedExecutor

    from graspq_core.cli.up import start_suite, stop_suite
    from graspq_core.learning import load_default_predictor, load_model
    from graspq_core.ranking import GraspPipeline, ranking_context
    from graspq_nodes import conversions as cv

    pose = _resting_pose(args.object, args.hand)
    extra = ['-p', f'grasp_executor:object_id:={args.object}',
             '-p', f'grasp_executor:hand:={args.hand}']
    if args.model:
        extra += ['-p', f'success_predictor:model:={args.model}']
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    procs = start_suite(log_dir=os.path.join(root, 'log', 'bench_rank'), extra_args=extra,
                        nodes=('candidate_generator', 'metric_evaluator', 'success_predictor',
                               'grasp_ranker'))
    rclpy.init()
    node = rclpy.create_node('bench_rank')
    ex = MultiThreadedExecutor(num_threads=2)
    ex.add_node(node)
    threading.Thread(target=ex.spin, daemon=True).start()
    clients = {}
    for srv, name in ((RankGrasps, '/graspq/rank_grasps'),
                      (GenerateCandidates, '/graspq/generate_candidates'),
                      (EvaluateGrasps, '/graspq/evaluate_grasps'),
                      (PredictGrasps, '/graspq/predict_grasps')):
        clients[name] = node.create_client(srv, name)
        assert clients[name].wait_for_service(timeout_sec=120), name
    time.sleep(1.0)   # let the services match the new clients' reply readers (untimed)

    def call(srv, name, request):
        done = threading.Event()
        future = clients[name].call_async(request)
        future.add_done_callback(lambda _: done.set())
        done.wait(600)
        answer = future.result()
        assert answer is not None and answer.success, (name, answer and answer.message)
        return answer

    request = RankGrasps.Request(object_id=args.object, hand=args.hand, max_grasps=10,
                                 max_candidates=args.candidates, seed=0,
                                 object_pose=cv.pose_to_msg(pose))
    predictor = load_model(args.model) if args.model else load_default_predictor()
    pipeline = GraspPipeline()

    def local():
        return pipeline.rank(args.object, args.hand, predictor, 10,
                             max_candidates=args.candidates, object_pose=pose)
    try:
        start = time.perf_counter()
        first = call(RankGrasps, '/graspq/rank_grasps', request)
        first_ros = time.perf_counter() - start
        start = time.perf_counter()
        local()
        first_local = time.perf_counter() - start
        # interleaved, so that bursts of load on a shared machine hit both paths alike
        ros_all, local_all, local_cpu = [], [], 0.0
        nodes_cpu = dict.fromkeys(_cpu(procs), 0.0)
        for _ in range(args.repeat):
            before = _cpu(procs)
            start = time.perf_counter()
            answer = call(RankGrasps, '/graspq/rank_grasps', request)
            ros_all.append(time.perf_counter() - start)
            for k, v in _cpu(procs).items():
                nodes_cpu[k] += (v - before[k]) / args.repeat
            start, cpu = time.perf_counter(), time.process_time()
            ranked, _, _ = local()
            local_all.append(time.perf_counter() - start)
            local_cpu += (time.process_time() - cpu) / args.repeat
        ros, in_process = statistics.median(ros_all), statistics.median(local_all)
        # a call after a pause: the ranker has dropped its idle stage clients (CLIENT_IDLE) and
        # makes new ones, as for a user who asks now and then
        from graspq_nodes.grasp_ranker import CLIENT_IDLE
        time.sleep(CLIENT_IDLE + 1.0)
        start = time.perf_counter()
        call(RankGrasps, '/graspq/rank_grasps', request)
        sporadic = time.perf_counter() - start
        # the stages one by one, with the requests the ranker sends
        stages = {}
        t = time.perf_counter()
        gen = call(GenerateCandidates, '/graspq/generate_candidates', GenerateCandidates.Request(
            object_id=args.object, hand=args.hand, object_pose=cv.pose_to_msg(pose), quiet=True,
            max_candidates=args.candidates, seed=0))
        stages['generate_s'] = time.perf_counter() - t
        t = time.perf_counter()
        reachable, _ = pipeline.reachable(args.object, args.hand,
                                          [cv.candidate_from_msg(c)
                                           for c in gen.candidates.candidates], pose)
        stages['reachability_first_call_s'] = time.perf_counter() - t
        t = time.perf_counter()
        pipeline.reachable(args.object, args.hand, reachable, pose)
        ids = {c.id for c in reachable}
        stages['reachability_s'] = time.perf_counter() - t
        kept = [c for c in gen.candidates.candidates if c.id in ids]
        t = time.perf_counter()
        ev = call(EvaluateGrasps, '/graspq/evaluate_grasps', EvaluateGrasps.Request(
            object_id=args.object, candidates=kept, object_pose=cv.pose_to_msg(pose)))
        stages['evaluate_s'] = time.perf_counter() - t
        stages['evaluate_message'] = ev.message
        closed = [e for e in ev.evaluations if e.closure_status == 0]
        context = ranking_context(pipeline.object(args.object), pose)
        t = time.perf_counter()
        call(PredictGrasps, '/graspq/predict_grasps', PredictGrasps.Request(
            evaluations=closed, object_mass=context['object_mass'],
            object_volume=context['object_volume'],
            gravity=Vector3(x=context['gravity_x'], y=context['gravity_y'],
                            z=context['gravity_z'])))
        stages['predict_s'] = time.perf_counter() - t
        stages['message_bytes'] = {
            'candidates': len(_serialised(gen)), 'evaluations': len(_serialised(ev)),
            'ranked': len(_serialised(answer))}
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        stop_suite(procs)
    same = [g.evaluation.candidate.id for g in answer.grasps] == \
        [g.candidate.id for g in ranked]
    out = {'bench': 'rank', 'object': args.object, 'hand': args.hand,
           'candidates': args.candidates, 'evaluated': first.n_evaluated,
           'repeat': args.repeat, 'ros_service_s': ros, 'in_process_s': in_process,
           'ros_all_s': ros_all, 'in_process_all_s': local_all,
           'first_call_s': {'service': first_ros, 'in_process': first_local},
           'service_after_pause_s': sporadic,
           'cpu_s_per_call': {'service_nodes': nodes_cpu,
                              'service_total': sum(nodes_cpu.values()),
                              'in_process': local_cpu},
           'ratio': ros / in_process, 'target': TARGET, 'targets_met': ros / in_process <= TARGET,
           'same_ranking': same, 'stages': stages, 'message': answer.message,
           'load_average_1min': os.getloadavg()[0],
           'includes': 'warm calls at one explicit pose: service = RankGrasps round trip through '
                       'the ranker and three stage services; in process = GraspPipeline.rank '
                       '(grasp tables in memory)',
           'leaves_out': 'suite start-up; the first (cold) call of each path and a call after a '
                         'pause, reported apart; the tracker (explicit pose)'}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"graspq bench rank: {args.object} x {args.hand}, {args.candidates} candidates "
          f"({first.n_evaluated} closed), same explicit pose in both, median of {args.repeat} "
          f"warm calls; 1-min load {out['load_average_1min']:.1f}")
    print(f"  service {ros:.3f} s, in process {in_process:.3f} s: ratio {out['ratio']:.2f} "
          f"(target <= {TARGET}) {'ok' if out['targets_met'] else 'NOT met'}; same ranking: "
          f"{same}")
    print(f"  CPU per call: service {out['cpu_s_per_call']['service_total']:.3f} s in the nodes "
          f"({', '.join(f'{k} {v:.3f}' for k, v in nodes_cpu.items())}), in process "
          f"{local_cpu:.3f} s (on a loaded machine the CPU figures are the steadier ones)")
    print(f"  first call: service {first_ros:.2f} s, in process {first_local:.2f} s; a service "
          f"call after a pause of {CLIENT_IDLE + 1:g} s (new stage clients): {sporadic:.2f} s")
    print(f"  stages alone: generate {stages['generate_s']:.3f} s, arm checks before closing "
          f"{stages['reachability_s']:.3f} s (in process), evaluate {stages['evaluate_s']:.3f} s "
          f"({stages['evaluate_message']}), predict {stages['predict_s']:.3f} s; messages "
          f"{stages['message_bytes']} bytes")
    print(f"  includes: {out['includes']}; leaves out: {out['leaves_out']}")
    return 0


def _serialised(msg):
    from rclpy.serialization import serialize_message
    return serialize_message(msg)


def _cpu(procs):
    """CPU seconds (user + system, all threads) used so far by each node process."""
    ticks = os.sysconf('SC_CLK_TCK')
    out = {}
    for name, proc in procs:
        with open(f'/proc/{proc.pid}/stat') as f:
            fields = f.read().rsplit(')', 1)[1].split()
        out[name] = (int(fields[11]) + int(fields[12])) / ticks
    return out
