"""Contact regions: the whole patch where a touching link lies on the object, not one point of it.

Bullet's persistent manifold holds one point per pair of convex shapes after each step (GJK/EPA)
and only adds more as the bodies move against each other; a finger pad squeezed still against a
cylinder or a box face is read as a single point where the real contact is a line or a patch
(issue #12: on the built-in objects about 4 in 5 touching Barrett links had one manifold point).
A point contact with friction resists no torque about its normal nor, with its neighbours of
other links, about the lines through them; the line contact it stands for does. GraspIt reports
every point of the two bodies within its contact threshold (0.2 mm) and drops duplicates closer
than 3 mm (``CollisionInterface::removeContactDuplicates``); OpenRAVE's grasper reports every
point of ODE's contact sets, unmerged. So, for every link Bullet reports in contact:

1. points sampled on the link's collision primitives (from its URDF: boxes, cylinders, spheres;
   a grid of :data:`SPACING`) are placed where the link is and taken into the object frame,
   those within :data:`REACH` of the link's manifold points;
2. their signed distances to the shape Bullet collides with (the object's convex parts, as
   half-spaces) are taken;
3. the points no more than ``tol`` farther out than the link's deepest point form its contact
   region (the layer of GraspIt's threshold, measured from where the link actually is, so
   Bullet's collision margin does not enter); each lands on the face that gives its distance,
   with that face's inward normal;
4. region points farther than ``merge_radius`` from every manifold contact of the link are
   merged among themselves as before (``merge_radius``, mean point and normal) and join the
   manifold contacts, which stay as Bullet read them (so no contact is moved and a grasp in
   force closure stays in it): a 23 mm-wide pad on a cylinder becomes points 3 mm apart along
   its line.
   The merged contacts are then projected onto the original mesh like any other
   (:func:`graspq_core.closure.projection.on_original_surface`).

The normal force Bullet measured stays with the manifold points (region points carry 0 N), so
a link's summed force is unchanged. docs/hands.md, "Closure", 4.
"""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as pb
from scipy.spatial.transform import Rotation

from graspq_core.caching import BoundedCache
from graspq_core.closure.contacts import _merge
from graspq_core.types import Contact

#: m, grid spacing of the points sampled on a link's collision surface (below the 3 mm merge).
SPACING = 0.002
#: m, region points lie within this of one of the link's manifold contacts (a finger link's
#: length: a pad lying flat along its length touches over its length; it bounds the cost).
REACH = 0.05
_SURFACES = BoundedCache(8)
_PLANES = BoundedCache(16)


def _grid(length, spacing):
    n = max(int(math.ceil(length / spacing)), 1)
    return (np.arange(n) + 0.5) / n * length - length / 2.0


def box_points(size, spacing=SPACING):
    """Grid points on the six faces of a box of ``size`` (3,) centred at the origin."""
    size = np.asarray(size, float)
    out = []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        gu, gv = np.meshgrid(_grid(size[u], spacing), _grid(size[v], spacing), indexing='ij')
        for sign in (-1.0, 1.0):
            p = np.zeros((gu.size, 3))
            p[:, u], p[:, v], p[:, axis] = gu.ravel(), gv.ravel(), sign * size[axis] / 2.0
            out.append(p)
    return np.vstack(out)


def cylinder_points(radius, length, spacing=SPACING):
    """Points on a cylinder about z (mantle rings and end discs), centred at the origin."""
    k = max(int(math.ceil(2 * math.pi * radius / spacing)), 8)
    angles = 2 * math.pi * np.arange(k) / k
    zs = _grid(length, spacing)
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    mantle = np.hstack([np.repeat(ring, len(zs), axis=0)[:, :2],
                        np.tile(zs, k)[:, None]])
    discs = []
    for r in np.arange(spacing / 2, radius, spacing):
        m = max(int(math.ceil(2 * math.pi * r / spacing)), 3)
        a = 2 * math.pi * np.arange(m) / m
        discs.append(np.stack([r * np.cos(a), r * np.sin(a)], axis=1))
    disc = np.vstack(discs) if discs else np.zeros((1, 2))
    ends = [np.hstack([disc, np.full((len(disc), 1), s * length / 2.0)]) for s in (-1.0, 1.0)]
    return np.vstack([mantle] + ends)


def sphere_points(radius, spacing=SPACING):
    """Fibonacci points on a sphere centred at the origin."""
    n = max(int(math.ceil(4 * math.pi * radius * radius / spacing ** 2)), 12)
    i = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * i / n)
    theta = math.pi * (1 + 5 ** 0.5) * i
    return radius * np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi),
                              np.cos(phi)], axis=1)


def link_surfaces(urdf_path, spacing=SPACING):
    """Points on every link's collision primitives, in that link's URDF frame.

    Returns
    -------
    dict link name -> (k, 3) float, m (links without box / cylinder / sphere collisions absent)
    """
    def build():
        out = {}
        root = ET.parse(str(urdf_path)).getroot()
        for link in root.iter('link'):
            parts = []
            for col in link.findall('collision'):
                origin = col.find('origin')
                xyz = np.zeros(3) if origin is None else np.array(
                    [float(v) for v in origin.get('xyz', '0 0 0').split()])
                rpy = (0.0, 0.0, 0.0) if origin is None else tuple(
                    float(v) for v in origin.get('rpy', '0 0 0').split())
                geom = col.find('geometry')
                if geom is None:
                    continue
                box, cyl, sphere = geom.find('box'), geom.find('cylinder'), geom.find('sphere')
                if box is not None:
                    p = box_points([float(v) for v in box.get('size', '0 0 0').split()], spacing)
                elif cyl is not None:
                    p = cylinder_points(float(cyl.get('radius', 0.0)),
                                        float(cyl.get('length', 0.0)), spacing)
                elif sphere is not None:
                    p = sphere_points(float(sphere.get('radius', 0.0)), spacing)
                else:
                    continue
                # URDF rpy: fixed-axis roll, pitch, yaw (scipy's extrinsic 'xyz')
                parts.append(p @ Rotation.from_euler('xyz', rpy).as_matrix().T + xyz)
            if parts:
                out[link.get('name')] = np.vstack(parts)
        return out
    return _SURFACES.get((str(urdf_path), float(spacing)), build)


def link_frames(client, body, link_names):
    """World <- URDF frame of every link of a body: dict link name -> (4, 4) float."""
    frames = {}
    for index, name in link_names.items():
        if index < 0:
            pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
            info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
            # the base's pose is its inertial frame's; the URDF frame is offset from it
            inv_pos, inv_orn = pb.invertTransform(info[3], info[4])
            pos, orn = pb.multiplyTransforms(pos, orn, inv_pos, inv_orn)
        else:
            state = pb.getLinkState(body, index, computeForwardKinematics=True,
                                    physicsClientId=client)
            pos, orn = state[4], state[5]
        m = np.eye(4)
        m[:3, :3] = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        m[:3, 3] = pos
        frames[name] = m
    return frames


def part_planes(path):
    """The convex parts of an OBJ file (one ``o`` group each, as pybullet loads a free body's
    shape) as half-spaces: list of (4, m) float arrays [a | b] with a . x + b <= 0 inside."""
    def build():
        from scipy.spatial import ConvexHull
        groups: list[set[int]] = []
        rows: list[list[float]] = []
        used: set[int] | None = None
        with open(str(path)) as f:
            for line in f:
                if line.startswith('v '):
                    rows.append([float(v) for v in line.split()[1:4]])
                elif line.startswith('o ') or line.startswith('g '):
                    used = set()
                    groups.append(used)
                elif line.startswith('f '):
                    if used is None:
                        used = set()
                        groups.append(used)
                    used.update(int(t.split('/')[0]) - 1 for t in line.split()[1:])
        vertices = np.asarray(rows, float)
        out = []
        for g in groups:
            if len(g) >= 4:
                hull = ConvexHull(vertices[sorted(g)])
                out.append(hull.equations.T.copy())
        return out
    return _PLANES.get(str(path), build)


def parts_distance(points, planes):
    """Signed distance of points to a union of convex parts (< 0 inside), and the outward unit
    normal of the face that gives it. Exact inside a part and over the middle of its faces; a
    lower bound near edges, which is all a thin layer at the surface needs.

    Returns
    -------
    distance : (n,) float, m; normal : (n, 3) float
    """
    lifted = np.hstack([points, np.ones((len(points), 1))])
    best = np.full(len(points), np.inf)
    normal = np.zeros((len(points), 3))
    for eq in planes:
        values = lifted @ eq                                  # (n, m)
        face = np.argmax(values, axis=1)
        d = values[np.arange(len(points)), face]
        better = d < best
        best[better] = d[better]
        normal[better] = eq[:3, face[better]].T
    return best, normal


def add_regions(contacts, object_from_link, surfaces, planes, tol, merge_radius, reach=REACH):
    """The contacts with every touching link's contact region added (module doc).

    Parameters
    ----------
    contacts : list of types.Contact as Bullet reported them (object frame, on the collision
        geometry, normals into the object)
    object_from_link : dict link name -> (4, 4) float, object <- URDF link frame
    surfaces : dict link name -> (k, 3) float, :func:`link_surfaces`
    planes : the object's collision parts, :func:`part_planes`
    tol : float, m, region = link points at most this farther out than its deepest point
    merge_radius : float, m, a link's points closer than this merge (mean point and normal)
    reach : float, m

    Returns
    -------
    list of types.Contact: per link, its manifold contacts unchanged, then its region points
    (merged, force 0)
    """
    if not contacts or not planes:
        return contacts
    by_link: dict = {}
    for c in contacts:
        by_link.setdefault(c.link, []).append(c)
    out = []
    for link, own in by_link.items():
        points = surfaces.get(link)
        frame = object_from_link.get(link)
        if points is None or frame is None:
            out.extend(own)
            continue
        p = points @ frame[:3, :3].T + frame[:3, 3]
        anchors = np.array([c.point for c in own])
        near = np.min(np.linalg.norm(p[:, None, :] - anchors[None, :, :], axis=2), axis=1) <= reach
        p = p[near]
        if not len(p):
            out.extend(own)
            continue
        signed, normals_out = parts_distance(p, planes)
        region = signed <= signed.min() + tol
        # a region point lands on the face that gives its distance, with that face's normal;
        # points within merge_radius of a manifold contact are that contact (kept as Bullet
        # read it: at an edge its normal is Bullet's, which a mean with either face would move)
        spots = p[region] - signed[region, None] * normals_out[region]
        free = np.min(np.linalg.norm(spots[:, None, :] - anchors[None, :, :], axis=2),
                      axis=1) >= merge_radius
        out.extend(own)
        items = [(spots[i], -normals_out[region][i], 0.0) for i in np.flatnonzero(free)]
        joints = own[0].joints
        for pts, normals, _ in _merge(items, merge_radius):
            normal = np.mean(normals, axis=0)
            size = np.linalg.norm(normal)
            if size < 1e-6:
                continue
            out.append(Contact(point=np.mean(pts, axis=0), normal=normal / size, link=link,
                               joints=joints, force=0.0))
    return out
