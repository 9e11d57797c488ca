"""Reading a hand's contacts with an object in pybullet: the one contact reader of graspq.

The static closure, step 5 of the lift protocol and everything downstream (metrics, bags,
relabelling) read contacts through :func:`read_contacts`, so the grasp the ranker scores and the
grasp the executor makes are read the same way. Proximity queries used before closing
(:func:`in_collision`, :func:`signed_distance`) live here too.
"""

import numpy as np
import pybullet as pb

from graspq_core.types import Contact

# pybullet getContactPoints / getClosestPoints tuple fields
_LINK_A, _POINT_ON_B, _NORMAL_ON_B, _DISTANCE, _NORMAL_FORCE = 3, 6, 7, 8, 9


def read_contacts(client, hand_body, object_body, link_names, link_chains, contact_distance,
                  merge_radius, world_from_object=None):
    """Contacts between a hand body's links and an object body after the last simulation step.

    pybullet's manifold gives up to four points per link pair, often millimetres apart; points
    of one link closer than ``merge_radius`` are merged into one contact (mean point, mean normal,
    summed normal force).

    Parameters
    ----------
    client : int, pybullet client
    hand_body, object_body : int, body ids
    link_names : dict pybullet link index -> hand link name; contacts on other links are ignored
    link_chains : dict link name -> tuple of joint indices moving that link
        (:attr:`graspq_core.hands.HandModel.link_chains`)
    contact_distance : float, m, largest separation still read as a contact
    merge_radius : float, m
    world_from_object : (4, 4) float or None, the object pose: contacts are returned in the
        object frame; None returns them in pybullet's world frame

    Returns
    -------
    list of types.Contact: point on the object (m), unit normal **into** the object, link, joints,
    normal force (N)
    """
    raw = pb.getContactPoints(bodyA=hand_body, bodyB=object_body, physicsClientId=client)
    per_link: dict[str, list] = {}
    for c in raw:
        if c[_DISTANCE] > contact_distance or c[_LINK_A] not in link_names:
            continue
        per_link.setdefault(link_names[c[_LINK_A]], []).append(
            (np.array(c[_POINT_ON_B]), -np.array(c[_NORMAL_ON_B]), float(c[_NORMAL_FORCE])))
    if world_from_object is None:
        rotation, offset = np.eye(3), np.zeros(3)
    else:
        inverse = np.linalg.inv(world_from_object)
        rotation, offset = inverse[:3, :3], inverse[:3, 3]
    contacts = []
    for link, items in per_link.items():
        for points, normals, force in _merge(items, merge_radius):
            normal = np.mean(normals, axis=0)
            normal = rotation @ (normal / np.linalg.norm(normal))
            contacts.append(Contact(point=rotation @ np.mean(points, axis=0) + offset,
                                    normal=normal, link=link,
                                    joints=tuple(link_chains.get(link, ())), force=force))
    return contacts


def _merge(items, radius):
    """Greedy groups of (point, normal, force): a point joins the first group whose first point
    is closer than ``radius``. Returns list of (points, normals, summed force)."""
    groups: list[list] = []
    for point, normal, force in items:
        for g in groups:
            if np.linalg.norm(g[0][0] - point) < radius:
                g[0].append(point)
                g[1].append(normal)
                g[2] += force
                break
        else:
            groups.append([[point], [normal], force])
    return groups


def in_collision(client, body, other, penetration_tol):
    """True when ``body`` penetrates ``other`` deeper than ``penetration_tol`` (m)."""
    close = pb.getClosestPoints(body, other, distance=0.0, physicsClientId=client)
    return any(c[_DISTANCE] < -penetration_tol for c in close)


def signed_distance(client, body, other, horizon):
    """Smallest signed distance between two bodies, m (``horizon`` when farther than that)."""
    close = pb.getClosestPoints(body, other, distance=horizon, physicsClientId=client)
    return min((c[_DISTANCE] for c in close), default=horizon)
