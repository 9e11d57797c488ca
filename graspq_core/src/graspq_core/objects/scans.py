"""Scan-like test meshes: primitives at the density and roughness of a real object scan.

Scanned objects (YCB and the like) come as closed meshes of tens of thousands of small faces with
sub-millimetre noise. :func:`scan_mesh` makes such meshes from smooth profiles of revolution with
the built-ins' sizes, so the benchmarks and tests can measure what mesh detail costs without
shipping or downloading scans. :func:`detailed_sphere` gives the same sphere at several face
counts (icosphere levels).
"""

import numpy as np
import trimesh

from graspq_core.errors import InputError

KINDS = ('bottle', 'bowl')


def _bottle_profile():
    # drinks bottle 7 x 24 cm (primitives.bottle) with a rounded base, shoulder and cap
    t = np.linspace(0.0, 1.0, 400)
    r_body, h = 0.035, 0.24
    pts = []
    # base: quarter circle of 4 mm radius from the axis out to the wall
    a = np.linspace(-np.pi / 2, 0.0, 24)
    pts += [(0.0, 0.0)] + [(r_body - 0.004 + 0.004 * np.cos(x), 0.004 + 0.004 * np.sin(x))
                           for x in a]
    # wall to the shoulder, smooth shoulder (cosine) down to the neck
    pts += [(r_body, z) for z in np.linspace(0.01, 0.66 * h, 60)]
    s = t[t > 0][::4]
    pts += [(0.014 + (r_body - 0.014) * (1 + np.cos(np.pi * u)) / 2, 0.66 * h + u * 0.19 * h)
            for u in s]
    pts += [(0.014, z) for z in np.linspace(0.86 * h, 0.9 * h, 8)]
    pts += [(0.016, 0.9 * h + 1e-4), (0.016, h - 0.002), (0.014, h), (0.0, h)]
    return np.array(pts)


def _bowl_profile(radius=0.08, height=0.07, foot_radius=0.04, wall=0.005, n=120):
    # primitives.bowl's profile, finely sampled
    t = np.linspace(0.0, 1.0, n)
    outer_r = foot_radius + (radius - foot_radius) * np.sin(t * np.pi / 2)
    outer_z = wall + (height - wall) * (1 - np.cos(t * np.pi / 2))
    inner_r = np.maximum(outer_r[::-1] - wall, 0.0)
    inner_z = np.maximum(outer_z[::-1], 2 * wall)
    return np.array([(0, 0), (foot_radius, 0)] + list(zip(outer_r, outer_z))
                    + list(zip(inner_r[:-1], inner_z[:-1])) + [(0, 2 * wall)])


def _resample(profile, count):
    # points evenly spaced by arc length along the polyline (corners kept approximately)
    seg = np.linalg.norm(np.diff(profile, axis=0), axis=1)
    keep = np.r_[True, seg > 1e-9]
    profile = profile[keep]
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(profile, axis=0), axis=1))]
    u = np.linspace(0.0, s[-1], count)
    return np.column_stack([np.interp(u, s, profile[:, 0]), np.interp(u, s, profile[:, 1])])


def scan_mesh(kind='bottle', faces=80000, noise=1e-4, seed=0):
    """A closed, scan-like mesh of a built-in shape.

    Parameters
    ----------
    kind : {'bottle', 'bowl'}
    faces : int, about how many faces (within a few per cent)
    noise : float, m, standard deviation of the displacement of each vertex along its normal
        (clipped at 3 sigma); 0 gives the smooth surface
    seed : int

    Returns
    -------
    trimesh.Trimesh, metres, watertight, z up, base on z = 0, centred on the z axis
    """
    if kind not in KINDS:
        raise InputError(f'unknown scan kind {kind!r} (known: {", ".join(KINDS)})')
    if int(faces) < 200:
        raise InputError(f'a scan needs at least 200 faces, got {faces}')
    profile = _bottle_profile() if kind == 'bottle' else _bowl_profile()
    # faces ~ 2 * sections * (points - 1); square-ish faces: sections ~ perimeter / spacing
    length = np.linalg.norm(np.diff(profile, axis=0), axis=1).sum()
    perimeter = 2 * np.pi * profile[:, 0].max()
    count = max(int(np.sqrt(faces / 2 * length / perimeter)), 8)
    sections = max(int(faces / (2 * (count - 1))), 8)
    mesh = trimesh.creation.revolve(_resample(profile, count), sections=sections)
    mesh.merge_vertices()
    if mesh.volume < 0:
        mesh.invert()
    if noise > 0:
        rng = np.random.default_rng(seed)
        shift = np.clip(rng.normal(0.0, noise, len(mesh.vertices)), -3 * noise, 3 * noise)
        normals = mesh.vertex_normals.copy()
        mesh.vertices = mesh.vertices + normals * shift[:, None]
    bounds = mesh.bounds
    mesh.apply_translation([-(bounds[0, 0] + bounds[1, 0]) / 2,
                            -(bounds[0, 1] + bounds[1, 1]) / 2, -bounds[0, 2]])
    return mesh


def detailed_sphere(faces, radius=0.04):
    """The icosphere of ``radius`` with the face count nearest ``faces`` (20 * 4^k: 320, 1280,
    5120, 20480, 81920, ...).

    Returns
    -------
    trimesh.Trimesh, metres, centred on the origin
    """
    level = int(np.clip(np.round(np.log(max(faces, 20) / 20) / np.log(4)), 0, 7))
    return trimesh.creation.icosphere(subdivisions=level, radius=radius)
