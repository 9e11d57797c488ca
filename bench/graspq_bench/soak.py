"""``graspq bench soak``: many requests and tries through the suite; memory of every node.

Starts the six nodes (`graspq up`'s Suite, in namespace ``--namespace``), warms them up, then
sends ``--ranks`` RankGrasps requests (cycling over objects, hands and seeds) and ExecuteGrasp
goals of five tries each until ``--tries`` tries are done. The resident memory (VmRSS) of every
node is read when the suite is ready, after the warm-up (the reference: the first requests load
meshes, hands and models once and build the pybullet worlds and reachability checkers of each
object and hand, which the nodes' threads then borrow in turn), after the RankGrasps and at the
end; the figure is the growth from warm-up to end (target: <= 5 %). Not part of ``make bench``
(it runs for about half an hour): run it by name.
Needs ROS (``source env.sh``).
"""

import json
import os
import shutil
import statistics
import tempfile
import time


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('the six nodes under RankGrasps and ExecuteGrasp load, their resident memory'),
    'leaves_out': ('latency targets (see bench rank)')}

OBJECTS = ('bottle', 'cylinder')   # upright: most candidates close (main's closing model)
HANDS = ('barrett', 'sdh')


def add_arguments(p):
    p.add_argument('--ranks', type=int, default=1000, help='RankGrasps requests (default 1000)')
    p.add_argument('--tries', type=int, default=1000, help='executed tries (default 1000)')
    p.add_argument('--candidates', type=int, default=20, help='candidates per RankGrasps')
    p.add_argument('--warmup', type=int, default=100,
                   help='RankGrasps (and a tenth as many goals) before the reference RSS; they '
                        'cycle over the objects, hands and seeds, so 20 meet each once')
    p.add_argument('--namespace', default='/soak')
    p.add_argument('--out', default=None, help='also write the figures as JSON here')


def rss_kib(pid):
    """Resident set size of a process, KiB (VmRSS of /proc/PID/status)."""
    with open(f'/proc/{pid}/status') as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return 0


class NoAnswer(RuntimeError):
    """A request or goal the suite did not answer in time."""


def _wait(executor, future, timeout):
    # spun by this thread only: rclpy's ActionClient loses goal responses that arrive while
    # another thread spins it (ros2/rclpy#1123)
    executor.spin_until_future_complete(future, timeout_sec=timeout)
    if not future.done():
        raise NoAnswer(f'no answer in {timeout} s')
    return future.result()


def run(args):
    import rclpy
    from rclpy.action import ActionClient
    from rclpy.executors import SingleThreadedExecutor

    from graspq_core.cli.up import Suite
    from graspq_msgs.action import ExecuteGrasp
    from graspq_msgs.srv import RankGrasps

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    bags = tempfile.mkdtemp(prefix='graspq_soak_bags_')
    ns = args.namespace
    suite = Suite(log_dir=os.path.join(root, 'log', 'soak'), namespace=ns, max_restarts=0,
                  extra_args=['-p', 'grasp_executor:object_id:=bottle',
                              '-p', 'grasp_executor:hand:=barrett',
                              '-p', f'grasp_executor:bag_dir:={bags}',
                              '-p', 'object_tracker:rate_hz:=20.0'])
    suite.start_all()
    pids = {name: p.pid for name, p in suite.procs.items()}
    context = rclpy.Context()
    context.init()
    node = rclpy.create_node('soak_client', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    figures = {'ranks': 0, 'rank_failures': 0, 'tries': 0, 'goals': 0, 'goal_failures': 0}
    try:
        ranker = node.create_client(RankGrasps, f'{ns}/rank_grasps')
        action = ActionClient(node, ExecuteGrasp, f'{ns}/execute_grasp')
        end = time.monotonic() + 120
        while not (ranker.service_is_ready() and action.server_is_ready()):
            if time.monotonic() > end:
                raise NoAnswer('the suite did not come up in 120 s')
            executor.spin_once(timeout_sec=0.1)
        # the ranker plans with the tracked pose, which the tracker publishes only once the
        # executor's simulation has given it the ground truth
        from geometry_msgs.msg import PoseStamped
        poses = []
        sub = node.create_subscription(PoseStamped, f'{ns}/object_pose', poses.append, 10)
        while not poses:
            if time.monotonic() > end:
                raise NoAnswer('no tracked object pose in 120 s')
            executor.spin_once(timeout_sec=0.1)
        node.destroy_subscription(sub)
        time.sleep(5.0)
        memory = {'ready': {n: rss_kib(p) for n, p in pids.items()}}
        requests = [RankGrasps.Request(object_id=o, hand=h, max_grasps=5,
                                       max_candidates=args.candidates, seed=s)
                    for s in range(5) for o in OBJECTS for h in HANDS]
        goal = _top_down_goal()

        def rank(req):
            t = time.perf_counter()
            answer = _wait(executor, ranker.call_async(req), 600)
            return answer, time.perf_counter() - t

        def execute():
            handle = _wait(executor, action.send_goal_async(goal), 60)
            result = _wait(executor, handle.get_result_async(), 600).result
            return result

        for i in range(args.warmup):  # warm-up: every object / hand pair in every thread
            assert rank(requests[i % len(requests)])[0].success
        for _ in range(max(1, args.warmup // 10)):
            assert execute().success
        memory['warm'] = {n: rss_kib(p) for n, p in pids.items()}
        latency = []
        t0 = time.perf_counter()
        for i in range(args.ranks):
            answer, dt = rank(requests[i % len(requests)])
            figures['ranks'] += 1
            figures['rank_failures'] += not answer.success
            latency.append(dt)
        figures['rank_wall_s'] = round(time.perf_counter() - t0, 1)
        memory['after_ranks'] = {n: rss_kib(p) for n, p in pids.items()}
        t0 = time.perf_counter()
        while figures['tries'] < args.tries:
            result = execute()
            figures['goals'] += 1
            figures['goal_failures'] += not result.success
            figures['tries'] += len(result.tries)
            if not result.tries:
                break  # nothing executes: a fault, reported below
        figures['try_wall_s'] = round(time.perf_counter() - t0, 1)
        memory['end'] = {n: rss_kib(p) for n, p in pids.items()}
        figures['rank_p50_s'] = round(statistics.median(latency), 3) if latency else None
        figures['restarts'] = sum(suite.restarts.values())
        figures['alive'] = all(p.poll() is None for p in suite.procs.values())
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        codes = suite.stop(20)
        shutil.rmtree(bags, ignore_errors=True)
    figures['exit_codes'] = codes
    figures['rss_kib'] = memory
    figures['growth_pct'] = {n: round(100.0 * (memory['end'][n] - memory['warm'][n])
                                      / memory['warm'][n], 2) for n in pids}
    if args.out:
        with open(args.out, 'w') as f:
            json.dump(figures, f, indent=2)
    if args.json:
        print(json.dumps(figures))
    else:
        print(f"soak: {figures['ranks']} RankGrasps ({figures['rank_failures']} failed, p50 "
              f"{figures['rank_p50_s']} s, {figures['rank_wall_s']} s), {figures['tries']} tries "
              f"in {figures['goals']} goals ({figures['goal_failures']} failed, "
              f"{figures['try_wall_s']} s); restarts {figures['restarts']}")
        print(f'{"node":<22}{"ready MiB":>10}{"warm MiB":>10}{"ranks MiB":>10}{"end MiB":>10}'
              f'{"growth":>9}')
        for n in pids:
            print(f'{n:<22}{memory["ready"][n] / 1024:>10.1f}{memory["warm"][n] / 1024:>10.1f}'
                  f'{memory["after_ranks"][n] / 1024:>10.1f}{memory["end"][n] / 1024:>10.1f}'
                  f'{figures["growth_pct"][n]:>8.2f}%')
    ok = (figures['rank_failures'] == 0 and figures['goal_failures'] == 0 and figures['alive']
          and all(g <= 5.0 for g in figures['growth_pct'].values()))
    return 0 if ok else 1


def _top_down_goal():
    from graspq_core.execution.handmade import top_down_candidate
    from graspq_core.simulation.world import World
    from graspq_core.objects import load_object
    from graspq_msgs.action import ExecuteGrasp
    from graspq_nodes.conversions import candidate_to_msg
    world = World.create(load_object('bottle', variant='light'), 'barrett')
    try:
        candidate = top_down_candidate(world, candidate_id='soak-top-down')
    finally:
        world.close()
    return ExecuteGrasp.Goal(candidate=candidate_to_msg(candidate), variant='light',
                             min_tries=5, max_tries=5)
