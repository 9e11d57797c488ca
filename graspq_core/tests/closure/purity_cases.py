"""Closings for the purity tests: the cases, a bit-exact digest of a closure, and (run as a
script) the reference, every case closed in a brand-new world of a brand-new process.

    python purity_cases.py OUT.json
"""

import json
import sys

from graspq_core.ranking import GraspPipeline
from graspq_core.types import Pose

#: objects that roll or tip when they come to rest, and ones that stand still; both hands
OBJECTS = ('bottle', 'mug', 'lemon', 'cylinder')
HANDS = ('barrett', 'sdh')
POSES = (0, 1)
PER_CASE = 6


def cases(pipeline):
    """[(object id, hand, resting pose, Candidate)]: candidates generated for each resting pose
    (hand above the table), so that most of them close on the object."""
    from graspq_core.simulation.world import World
    out = []
    for object_id in OBJECTS:
        obj = pipeline.object(object_id)
        for hand in HANDS:
            for pose in POSES:
                world = World.create(obj, pipeline.hand(hand), None, arm=False)
                try:
                    rest = Pose.from_matrix(world.resting_pose(pose), 'world')
                finally:
                    world.close()
                found = pipeline.generate(object_id, hand, 40, seed=3, object_pose=rest)
                for candidate in found[:PER_CASE]:
                    candidate.hand = hand
                    out.append((object_id, hand, pose, candidate))
    return out


def digest(result):
    """Everything a closure gives, as JSON-exact Python values (floats by repr)."""
    grasp = result.grasp
    if grasp is None:
        return [result.status, int(result.steps)]
    contacts = [[c.link, *map(float, c.point), *map(float, c.normal), float(c.force)]
                for c in grasp.contacts]
    metrics = None if result.metrics is None else \
        [float(v) for v in result.metrics.values] + [bool(result.metrics.force_closure)]
    return [result.status, int(result.steps), contacts,
            [float(v) for v in grasp.joint_positions],
            [*map(float, grasp.hand_pose.position), *map(float, grasp.hand_pose.quaternion)],
            float(result.info.get('moved', 0.0)), metrics]


def reference(path):
    """Close every case in a new world (one per closing) and write the digests to ``path``."""
    from graspq_core.closure import close_candidate
    from graspq_core.simulation.world import World
    pipeline = GraspPipeline(tables=False)
    out = []
    for object_id, hand, pose, candidate in cases(pipeline):
        obj, model = pipeline.object(object_id), pipeline.hand(hand)
        world = World.create(obj, model, None, arm=False)
        try:
            out.append(digest(close_candidate(obj, model, candidate, pose, world=world)))
        finally:
            world.close()
    with open(path, 'w') as f:
        json.dump(out, f)


if __name__ == '__main__':
    reference(sys.argv[1])
