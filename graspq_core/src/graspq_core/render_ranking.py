"""Pictures of handed-out candidates, rebuilt from the candidate registry.

:func:`rebuild_closure` closes a registry entry again (the one closing model, no noise: the
same closure as the ranking's) in a closure world of its own and hands the world over while the
hand is still closed; :func:`render_ranking` lays the top grasps of a ranking side by side in
one PNG, hand closed, contacts red with their normals green, rank and predicted success over
each. Both work from ids alone, so they draw whatever sampler generated the candidates.
"""

import contextlib
import math

import numpy as np

from graspq_core.errors import InputError
from graspq_core.files import save_figure

#: m: a rebuilt closure that closes from farther than this from the ranking's pose is reported
SAME_POSE = 1e-3


def entry_for(candidate_id, object_id=None, hand=None):
    """The registry entry of ``candidate_id``; InputError when no ranking handed it out here,
    or when it was handed out for another object or hand than the ones named."""
    from graspq_core.candidate_registry import lookup
    item = lookup(candidate_id)
    if item is None:
        raise InputError(f'candidate {candidate_id!r} was not handed out by a ranking on this '
                         'machine (graspq rank, RankGrasps or the demo record the ids they print)')
    for key, given in (('object_id', object_id), ('hand', hand)):
        if given is not None and not _same(item[key], given):
            raise InputError(f'candidate {candidate_id!r} was handed out for object '
                             f'{item["object_id"]!r} and hand {item["hand"]!r}, not {given!r}')
    return item


def _same(recorded, given):
    import os
    if recorded == given:
        return True
    # a mesh or hand folder may be named by another path to the same file
    return os.path.exists(given) and os.path.exists(recorded) and \
        os.path.samefile(given, recorded)


@contextlib.contextmanager
def rebuild_closure(item, obj, hand):
    """Close the entry's candidate again; yields (candidate, ClosureResult, offset m between
    the pose it closed from and the ranking's or None, world <- object (4, 4) as closed) while
    its world still holds the hand as closed (for a picture)."""
    from graspq_core.candidate_registry import candidate_of, closed_from
    from graspq_core.closure import close_candidate, closure_world
    candidate = candidate_of(item)
    with closure_world(obj, hand) as world:
        result = close_candidate(obj, hand, candidate, int(item['orientation_id']), world)
        expected = closed_from(item)
        offset = None
        if expected is not None and result.grasp is not None \
                and result.grasp.hand_pose is not None:
            offset = float(np.linalg.norm(result.grasp.hand_pose.position - expected.position))
        yield candidate, result, offset, world.object_pose()


def render_ranking(grasps, object_id, hand_name, path, size=(420, 340), columns=4):
    """One PNG of ranked grasps side by side.

    Parameters
    ----------
    grasps : list of (rank int, candidate id str, p_success float), best first
    object_id, hand_name : str, as the ranking named them (object and hand are loaded from them)
    path : str, the PNG to write
    size : (width, height) pixels of each picture
    columns : int, pictures per row

    Returns
    -------
    list of dict per grasp: rank, candidate_id, status, n_contacts, offset_m (None: unknown)
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object
    from graspq_core.render import draw_grasp, grasp_image
    if not grasps:
        raise InputError('no ranked grasps to render')
    obj, hand = load_object(object_id), load_hand(hand_name)
    columns = max(1, min(int(columns), len(grasps)))
    rows = math.ceil(len(grasps) / columns)
    width, height = size
    fig = Figure(figsize=(columns * width / 100, rows * (height + 40) / 100), dpi=100)
    FigureCanvasAgg(fig)
    summary = []
    for i, (rank, candidate_id, p_success) in enumerate(grasps):
        item = entry_for(candidate_id, object_id, hand_name)
        with rebuild_closure(item, obj, hand) as (_, result, offset, placed):
            rgb, contacts = grasp_image(result, obj, size=size, world_from_object=placed)
        ax = fig.add_subplot(rows, columns, i + 1)
        draw_grasp(ax, rgb, contacts)
        ax.set_title(f'#{rank}  p_success {p_success:.2f}\n{candidate_id}  '
                     f'{len(contacts)} contacts', fontsize=9)
        summary.append({'rank': rank, 'candidate_id': candidate_id, 'status': result.status,
                        'n_contacts': len(contacts), 'offset_m': offset})
    fig.suptitle(f'{obj.id} x {hand.name}: the {len(grasps)} best ranked grasps (hand closed; '
                 'contacts red, normals green)', fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / (rows * (height + 40) / 100)))
    save_figure(fig, path, dpi=100)
    return summary
