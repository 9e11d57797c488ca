"""Hand-made candidates for tests, benchmarks and demos: a top-down or a side grasp.

Generated candidates (:mod:`graspq_core.candidates`) cover the object; these few are placed on
purpose, e.g. a centred power grasp that should hold, or one far off the centre that should not.
"""

import numpy as np

from graspq_core.candidates import Candidate
from graspq_core.types import Pose


def top_down_candidate(world, orientation_id=0, standoff=0.01, roll=0.0, offset=(0.0, 0.0),
                       preshape_index=0, candidate_id=None):
    """A candidate approaching straight down onto the object's bounding-box top.

    Parameters
    ----------
    world : World (for the object, its stable pose and the hand)
    orientation_id : int, the stable pose the candidate is built for
    standoff : float, m, palm surface above the top of the object's bounding box
    roll : float, rad, hand rotation about the (vertical) approach axis
    offset : (2,) float, m, horizontal offset of the palm centre from the box centre (world x, y)
    preshape_index : int
    candidate_id : str or None

    Returns
    -------
    candidates.Candidate (pose in the object frame)
    """
    obj, hand = world.obj, world.hand
    rest = world.stable_pose(orientation_id)
    corners = np.array([[x, y, z] for x in obj.bounds[:, 0] for y in obj.bounds[:, 1]
                        for z in obj.bounds[:, 2]])
    top = (corners @ rest[:3, :3].T + rest[:3, 3])[:, 2].max()
    centre = rest[:3, :3] @ obj.center + rest[:3, 3]
    c, s = np.cos(roll), np.sin(roll)
    pose = np.eye(4)
    # hand +z points down; x stays along world x before the roll
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0]) @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    pose[:3, 3] = [centre[0] + offset[0], centre[1] + offset[1],
                   top + standoff + hand.palm_offset]
    in_object = np.linalg.inv(rest) @ pose
    name = candidate_id or (f'top-o{orientation_id}-s{standoff:.3f}-r{roll:.2f}-'
                            f'x{offset[0]:.3f}-y{offset[1]:.3f}')
    preshape = dict(hand.preshapes[preshape_index])
    return Candidate(name, obj.id, hand.name, Pose.from_matrix(in_object, 'object'), preshape,
                     preshape_index)


def side_candidate(world, orientation_id=0, height=0.5, direction=(0.0, -1.0), standoff=0.0,
                   roll=0.0, preshape_index=0, candidate_id=None):
    """A candidate approaching the object horizontally, its approach axis through the vertical
    line of the object's centre.

    Parameters
    ----------
    world : World (for the object, its stable pose and the hand)
    orientation_id : int, the stable pose the candidate is built for
    height : float, where the approach axis crosses the object, as a share of its resting height
    direction : (2,) float, the approach direction in the world's x-y plane (default: along -y)
    standoff : float, m, palm surface from the object's bounding box along the approach
    roll : float, rad, hand rotation about the approach axis (0: the hand's x axis vertical)
    preshape_index : int
    candidate_id : str or None

    Returns
    -------
    candidates.Candidate (pose in the object frame; ``approach['standoff']`` for the closure's
    contact approach)
    """
    obj, hand = world.obj, world.hand
    rest = world.stable_pose(orientation_id)
    corners = np.array([[x, y, z] for x in obj.bounds[:, 0] for y in obj.bounds[:, 1]
                        for z in obj.bounds[:, 2]]) @ rest[:3, :3].T + rest[:3, 3]
    centre = rest[:3, :3] @ obj.center + rest[:3, 3]
    z_axis = np.r_[np.asarray(direction, float), 0.0]
    z_axis /= np.linalg.norm(z_axis)
    x_axis = np.array([0.0, 0.0, 1.0])
    c, s = np.cos(roll), np.sin(roll)
    y_axis = np.cross(z_axis, x_axis)
    x_axis, y_axis = c * x_axis + s * y_axis, -s * x_axis + c * y_axis
    low, high = corners[:, 2].min(), corners[:, 2].max()
    reach = float(np.max(-(corners[:, :2] - centre[:2]) @ z_axis[:2]))   # the near face
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x_axis, y_axis, z_axis])
    pose[:3, 3] = np.r_[centre[:2], low + height * (high - low)] \
        - (reach + standoff + hand.palm_offset) * z_axis
    in_object = np.linalg.inv(rest) @ pose
    name = candidate_id or (f'side-o{orientation_id}-h{height:.2f}-s{standoff:.3f}-'
                            f'd{direction[0]:.1f},{direction[1]:.1f}')
    return Candidate(name, obj.id, hand.name, Pose.from_matrix(in_object, 'object'),
                     dict(hand.preshapes[preshape_index]), preshape_index,
                     approach={'standoff': float(standoff)})


def upright_orientation(obj):
    """Index of the stable pose whose gravity vector is closest to the object's -z, i.e. the
    object standing as modelled (built-ins have z up)."""
    best, best_dot = 0, -np.inf
    for i, (matrix, _) in enumerate(obj.stable_poses()):
        gravity = matrix[:3, :3].T @ np.array([0.0, 0.0, -1.0])
        if gravity[2] * -1 > best_dot:
            best, best_dot = i, -gravity[2]
    return best
