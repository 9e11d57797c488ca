"""``graspq bench rank``: RankGrasps latency through the ROS service vs the same pipeline
in-process (needs ROS: run it from ``source env.sh``).

Starts the suite (`graspq up`), calls /graspq/rank_grasps REPEAT times for N candidates, then runs
GraspPipeline.rank in this process on the same request; prints both and the ROS overhead.
"""

import json
import os
import statistics
import threading
import time


def add_arguments(p):
    p.add_argument('--object', default='bottle')
    p.add_argument('--hand', default='barrett')
    p.add_argument('--candidates', type=int, default=200)
    p.add_argument('--repeat', type=int, default=3)
    p.add_argument('--model', default='', help="model directory ('' = shipped default)")


def run(args):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from graspq_core.cli.up import start_suite, stop_suite
    from graspq_core.ranking import GraspPipeline
    from graspq_msgs.srv import RankGrasps
    from graspq_nodes.success_predictor import load_predictor

    extra = ['-p', f'grasp_executor:object_id:={args.object}',
             '-p', f'grasp_executor:hand:={args.hand}']
    if args.model:
        extra += ['-p', f'success_predictor:model:={args.model}']
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    procs = start_suite(log_dir=os.path.join(root, 'log', 'bench_rank'), extra_args=extra,
                        nodes=('object_tracker', 'candidate_generator', 'metric_evaluator',
                               'success_predictor', 'grasp_ranker', 'grasp_executor'))
    rclpy.init()
    node = rclpy.create_node('bench_rank')
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    threading.Thread(target=ex.spin, daemon=True).start()
    try:
        client = node.create_client(RankGrasps, '/graspq/rank_grasps')
        assert client.wait_for_service(timeout_sec=120)
        req = RankGrasps.Request(object_id=args.object, hand=args.hand, max_grasps=10,
                                 max_candidates=args.candidates, seed=0)

        def call():
            done = threading.Event()
            f = client.call_async(req)
            f.add_done_callback(lambda _: done.set())
            done.wait(600)
            return f.result()

        first = call()  # warm-up: loads objects and hands in every node
        assert first.success, first.message
        ros = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            r = call()
            ros.append(time.perf_counter() - t)
            assert r.success, r.message
        # the pose the ranker used: the tracked one; the in-process run uses the true resting pose
        from graspq_core.simulation.world import World
        from graspq_core.objects import load_object
        from graspq_core.types import Pose
        world = World.create(load_object(args.object, variant='light'), args.hand)
        object_pose = Pose.from_matrix(world.resting_pose(0), 'world')
        world.close()
        pipeline = GraspPipeline()
        predictor, _ = load_predictor(args.model)
        pipeline.rank(args.object, args.hand, predictor, 10, max_candidates=args.candidates,
                      object_pose=object_pose)  # warm-up
        local = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            pipeline.rank(args.object, args.hand, predictor, 10, max_candidates=args.candidates,
                          object_pose=object_pose)
            local.append(time.perf_counter() - t)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        stop_suite(procs)
    out = {'candidates': args.candidates, 'evaluated': first.n_evaluated, 'repeat': args.repeat,
           'ros_service_s': statistics.median(ros), 'in_process_s': statistics.median(local),
           'ros_all_s': ros, 'in_process_all_s': local}
    out['ros_overhead'] = out['ros_service_s'] / out['in_process_s'] - 1.0
    if args.json:
        print(json.dumps(out))
    else:
        print(f"RankGrasps, {args.candidates} candidates ({first.n_evaluated} closed): "
              f"service {out['ros_service_s']:.2f} s, in-process {out['in_process_s']:.2f} s, "
              f"ROS overhead {100 * out['ros_overhead']:+.1f} % (median of {args.repeat})")
    return 0
