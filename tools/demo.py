"""`make demo`: graspq's main job on its embedded default.

Brings the node suite up (separate processes), calls "rank grasps for object" for the default
object and hand, executes the best candidates through the ExecuteGrasp action (the ten-step lift
protocol in pybullet, every try logged to a rosbag2 MCAP bag under bags/), prints the ranked table
with predictions and experimental scores, and shuts the suite down.
"""

import argparse
import math
import os
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--object', default='bottle')
    p.add_argument('--hand', default='barrett')
    p.add_argument('--candidates', type=int, default=120, help='candidates to generate and rank')
    p.add_argument('--rank', type=int, default=30, help='ranked grasps to ask for')
    p.add_argument('--execute', type=int, default=3,
                   help='best candidates to execute (infeasible ones are skipped, as the '
                        'operator does in step 3 of the protocol)')
    p.add_argument('--tries', default='3-5', help='tries per candidate, MIN-MAX')
    p.add_argument('--bag-dir', default=os.path.join(ROOT, 'bags', 'demo'))
    p.add_argument('--seed', type=int, default=7)
    p.add_argument('--render', default=None, metavar='DIR',
                   help='where to draw the best ranked grasps side by side '
                        '(DIR/ranked_<object>_<hand>.png; default: the bag folder; "" = none)')
    p.add_argument('--render-top', type=int, default=4, help='grasps to draw (default 4)')
    return p.parse_args()


def wait(future, timeout):
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        raise TimeoutError('no answer in time')
    return future.result()


def main():
    args = parse_args()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import rclpy
    from rclpy.action import ActionClient
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from graspq_core.cli.up import start_suite, stop_suite
    from graspq_msgs.action import ExecuteGrasp
    from graspq_msgs.srv import RankGrasps

    min_tries, max_tries = (int(v) for v in args.tries.split('-'))
    log_dir = os.path.join(ROOT, 'log', 'demo')
    extra = ['-p', f'grasp_executor:bag_dir:={args.bag_dir}',
             '-p', f'grasp_executor:object_id:={args.object}',
             '-p', f'grasp_executor:hand:={args.hand}',
             '-p', f'object_tracker:object_id:={args.object}']
    print(f'[demo] starting the graspq suite (logs in {os.path.relpath(log_dir, ROOT)}/)')
    procs = start_suite(log_dir=log_dir, extra_args=extra)
    rclpy.init()
    node = rclpy.create_node('graspq_demo')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    status = 1
    try:
        rank_client = node.create_client(RankGrasps, '/graspq/rank_grasps')
        if not rank_client.wait_for_service(timeout_sec=60):
            raise RuntimeError('grasp_ranker did not come up (see log/demo/)')
        # the tracker publishes once the executor's simulation gave it the object's ground truth
        from geometry_msgs.msg import PoseStamped
        poses = []
        sub = node.create_subscription(PoseStamped, '/graspq/object_pose', poses.append, 10)
        end = time.monotonic() + 90
        while not poses and time.monotonic() < end:
            time.sleep(0.1)
        node.destroy_subscription(sub)
        if not poses:
            raise RuntimeError('no tracked object pose on /graspq/object_pose (see log/demo/)')
        time.sleep(0.5)  # the ranker's subscription gets it too
        t0 = time.monotonic()
        request = RankGrasps.Request(object_id=args.object, hand=args.hand, max_grasps=args.rank,
                                     max_candidates=args.candidates, seed=args.seed)
        ranked = wait(rank_client.call_async(request), 600)
        if not ranked.success:
            raise RuntimeError(f'rank_grasps failed: {ranked.message}')
        print(f'[demo] rank_grasps: {ranked.message} in {time.monotonic() - t0:.1f} s')
        render_dir = args.bag_dir if args.render is None else args.render
        if render_dir and ranked.grasps:
            render(ranked, args, render_dir)

        action = ActionClient(node, ExecuteGrasp, '/graspq/execute_grasp')
        if not action.wait_for_server(timeout_sec=60):
            raise RuntimeError('grasp_executor did not come up (see log/demo/)')
        executed = {}
        for g in ranked.grasps:
            if sum(r.cluster_label.value != 0 for r in executed.values()) >= args.execute:
                break
            goal = ExecuteGrasp.Goal(candidate=g.evaluation.candidate, variant='light',
                                     min_tries=min_tries, max_tries=max_tries)
            steps = []
            handle = wait(action.send_goal_async(
                goal, feedback_callback=lambda f, steps=steps: steps.append(f.feedback)), 60)
            if not handle.accepted:
                raise RuntimeError(f'goal for {goal.candidate.id} rejected')
            result = wait(handle.get_result_async(), 900).result
            executed[g.evaluation.candidate.id] = result
            scores = ' '.join(('?', 'S', 'F')[t.score.value] for t in result.tries)
            reasons = sorted({t.reason for t in result.tries})
            print(f'[demo] executed rank {g.rank} {g.evaluation.candidate.id}: '
                  f'{len(result.tries)} tries [{scores}] -> '
                  f'{label_name(result.cluster_label.value)} ({", ".join(reasons)}; '
                  f'{len(steps)} feedback messages)')
        shown = [g for g in ranked.grasps
                 if g.rank <= 8 or g.evaluation.candidate.id in executed]
        print_table(shown, executed)
        bag = next((r.bag_path for r in executed.values() if r.bag_path), '')
        if bag:
            print(f'[demo] bag: {os.path.relpath(bag, ROOT)} '
                  f'(graspq bag info {os.path.relpath(bag, ROOT)})')
        status = 0
    except (RuntimeError, TimeoutError) as exc:
        print(f'[demo] error: {exc}', file=sys.stderr)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        codes = stop_suite(procs)
        print('[demo] suite stopped: ' + ', '.join(f'{n}={c}' for n, c in codes.items()))
    del Parameter
    return status


def render(ranked, args, folder):
    """The best ranked grasps side by side, rebuilt by id from what the ranker recorded."""
    from graspq_core.errors import GraspqError
    from graspq_core.render_ranking import render_ranking
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f'ranked_{args.object}_{args.hand}.png')
    shown = ranked.grasps[:max(args.render_top, 1)]
    try:
        render_ranking([(g.rank, g.evaluation.candidate.id, g.prediction.success_probability)
                        for g in shown], args.object, args.hand, path)
    except GraspqError as exc:
        print(f'[demo] no picture of the ranking: {exc}', file=sys.stderr)
        return
    print(f'[demo] picture of the {len(shown)} best: {os.path.relpath(path, ROOT)} '
          f'(one of them alone: graspq render --object {args.object} --hand {args.hand} '
          f'--candidate {shown[0].evaluation.candidate.id} --out first.png)')


def label_name(value):
    return ('UNLABELED', 'ROBUST', 'FRAGILE', 'FUTILE')[value]


def fmt(v, digits=3):
    return '   nan' if v is None or (isinstance(v, float) and math.isnan(v)) else f'{v:.{digits}f}'


def print_table(grasps, executed):
    cols = ('rank', 'candidate', 'QA1', 'QB1', 'QC1', 'QD1', 'FC', 'p_success', 'predicted',
            'tries', 'label')
    rows = []
    for g in grasps:
        m, p = g.evaluation.metrics, g.prediction
        r = executed.get(g.evaluation.candidate.id)
        tries = (''.join(('?', 'S', 'F')[t.score.value] for t in r.tries) if r else '-')
        rows.append((str(g.rank), g.evaluation.candidate.id, fmt(m.qa1), fmt(m.qb1), fmt(m.qc1),
                     fmt(m.qd1), 'yes' if m.force_closure else 'no', fmt(p.success_probability, 2),
                     label_name(p.grasp_class.value), tries,
                     label_name(r.cluster_label.value) if r else '-'))
    widths = [max(len(c), *(len(row[i]) for row in rows)) for i, c in enumerate(cols)]
    line = '  '.join(c.ljust(w) for c, w in zip(cols, widths))
    print('\n' + line + '\n' + '-' * len(line))
    for row in rows:
        print('  '.join(v.ljust(w) for v, w in zip(row, widths)))
    print()


if __name__ == '__main__':
    sys.exit(main())
