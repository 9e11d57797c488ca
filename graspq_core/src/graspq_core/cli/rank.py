"""``graspq rank``: "rank grasps for object" in this process, the pipeline of the RankGrasps
service."""

import json
import math

from graspq_core.cli import object_options
from graspq_core.errors import InputError
from graspq_core.cli.ranges import COUNT, SEED, SHARE, integer


def _pose(text):
    import numpy as np

    from graspq_core.types import Pose
    try:
        values = [float(v) for v in text.split(',')]
    except ValueError:
        raise InputError(f'--pose takes x,y,z,qx,qy,qz,qw, got {text!r}') from None
    if len(values) != 7 or not all(math.isfinite(v) for v in values):
        raise InputError(f'--pose takes 7 finite numbers x,y,z,qx,qy,qz,qw, got {text!r}')
    q = np.array(values[3:])
    if abs(np.linalg.norm(q) - 1.0) > 1e-3:
        raise InputError('--pose quaternion must have unit length')
    return Pose(np.array(values[:3]), q / np.linalg.norm(q), 'world')


def _rank(args):
    from graspq_core.learning import load_default_predictor, load_model
    from graspq_core.ranking import GraspPipeline
    from graspq_core.types import Pose
    if args.top < 1:
        raise InputError(f'--top must be at least 1, got {args.top}')
    if args.candidates < 1:
        raise InputError(f'--candidates must be at least 1, got {args.candidates}')
    predictor = load_model(args.model) if args.model else load_default_predictor()
    from graspq_core.candidates import CandidateParams
    pipeline = GraspPipeline(CandidateParams(sampler=args.sampler))
    object_options.into_pipeline(pipeline, args)   # its mass from --mass / --density or the library
    if args.pose:
        pose = _pose(args.pose)
    else:  # where the simulated executor rests the object: stable pose K on its table
        with pipeline.reachability(args.object, args.hand) as checker:
            pose = Pose.from_matrix(checker.world.resting_pose(args.orientation), 'world')
    result = pipeline.rank_detailed(args.object, args.hand, predictor, args.top,
                                    args.min_success, args.candidates, args.seed, pose,
                                    reachable_only=not args.include_unreachable)
    rows = [_row(g) for g in result.ranked]
    if args.render:
        _render(args, result.ranked)
    if args.json:
        print(json.dumps({'object': args.object, 'hand': args.hand,
                          'object_pose': {'frame_id': pose.frame_id,
                                          'position': pose.position.tolist(),
                                          'quaternion': pose.quaternion.tolist()},
                          'n_candidates': result.n_candidates,
                          'n_evaluated': result.n_evaluated, 'dropped': result.dropped,
                          'context': result.context, 'grasps': rows}, default=float))
        return 0
    print(f'{len(rows)} grasps ranked of {result.n_evaluated} usable ({result.n_candidates} '
          f'candidates; dropped: '
          + (', '.join(f'{k} {v}' for k, v in sorted(result.dropped.items())) or 'none') + ')')
    print(f'{"rank":<5} {"candidate":<18} {"p_success":>9} {"class":<8} {"FC":<3} {"QC1":>6} '
          f'{"QA1":>6}')
    for r in rows:
        print(f'{r["rank"]:<5} {r["candidate_id"]:<18} {r["p_success"]:>9.3f} {r["class"]:<8} '
              f'{"yes" if r["force_closure"] else "no":<3} {r["QC1"]:>6.3f} {r["QA1"]:>6.3f}')
    return 0


def _render(args, ranked):
    """--render DIR: the top grasps side by side in DIR/ranked_<object>_<hand>.png."""
    import os
    import sys

    from graspq_core.render_ranking import render_ranking
    if not ranked:
        raise InputError('--render: no grasp was ranked')
    os.makedirs(args.render, exist_ok=True)
    name = f'ranked_{os.path.basename(args.object)}_{os.path.basename(args.hand)}.png'
    path = os.path.join(args.render, name)
    render_ranking([(g.rank, g.candidate.id, g.prediction['success_probability'])
                    for g in ranked[:RENDERED]], args.object, args.hand, path)
    print(f'{path}: the {min(len(ranked), RENDERED)} best grasps', file=sys.stderr)


#: grasps drawn by --render at most (two rows of four)
RENDERED = 8


def _row(ranked):
    metrics = ranked.closure.metrics
    row = {'rank': ranked.rank, 'candidate_id': ranked.candidate.id,
           'p_success': ranked.prediction['success_probability'],
           'class': ranked.prediction['class'],
           'p_robust': ranked.prediction['p_robust'], 'p_fragile': ranked.prediction['p_fragile'],
           'p_futile': ranked.prediction['p_futile'],
           'force_closure': bool(metrics.force_closure), **metrics.raw,
           'preshape_index': ranked.candidate.preshape_index,
           'hand_pose_object': {'position': ranked.candidate.pose.position.tolist(),
                                'quaternion': ranked.candidate.pose.quaternion.tolist()}}
    if ranked.reach is not None:
        row['arm_joints_pregrasp'] = ranked.reach.q_pre.tolist()
        row['arm_joints_grasp'] = ranked.reach.q_grasp.tolist()
    return row


def register(subparsers):
    p = subparsers.add_parser(
        'rank', help='rank grasps for an object by predicted success (no ROS needed)',
        description='Generate candidates, close them, keep those the arm can execute at the '
                    'object pose, predict their success and print the best: the pipeline of '
                    'the RankGrasps service, in this process.')
    object_options.add_object_arguments(p)
    object_options.add_sampler_argument(p)
    p.add_argument('--hand', required=True, help='hand name or folder')
    p.add_argument('--pose', help='object pose in the world frame, x,y,z,qx,qy,qz,qw (default: '
                                  "stable pose --orientation resting on the executor's table)")
    p.add_argument('--orientation', type=integer(0), default=0,
                   help='stable pose index when no --pose is given (default 0, most probable)')
    p.add_argument('--top', type=COUNT, default=10, help='grasps to return (default 10)')
    p.add_argument('--candidates', type=COUNT, default=200, help='candidates to generate')
    p.add_argument('--min-success', type=SHARE, default=0.0,
                   help='drop grasps predicted below this success probability')
    p.add_argument('--seed', type=SEED, default=0)
    p.add_argument('--model', help='model directory (default: the shipped ranking model)')
    p.add_argument('--include-unreachable', action='store_true',
                   help='do not drop grasps the arm cannot execute at the pose')
    p.add_argument('--json', action='store_true', help='print the ranking as JSON')
    p.add_argument('--render', metavar='DIR',
                   help=f'also draw the best grasps (at most {RENDERED}; hand closed, contacts, '
                        'p_success) side by side in DIR/ranked_<object>_<hand>.png')
    p.set_defaults(func=_rank)
