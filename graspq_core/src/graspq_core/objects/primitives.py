"""Closed primitive meshes with real-world sizes, modelled after the thesis's objects.

Every builder returns a watertight :class:`trimesh.Trimesh` in metres, z up, standing on z = 0
and centred on the z axis. Shapes of revolution are built from an ``(r, z)`` profile that starts
and ends on the axis, so the revolved surface is closed.
"""

import numpy as np
import trimesh

SECTIONS = 48


def _revolve(profile, sections=SECTIONS):
    mesh = trimesh.creation.revolve(np.asarray(profile, dtype=float), sections=sections)
    mesh.merge_vertices()
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def _on_floor(mesh):
    bounds = mesh.bounds
    mesh.apply_translation([-(bounds[0, 0] + bounds[1, 0]) / 2,
                            -(bounds[0, 1] + bounds[1, 1]) / 2, -bounds[0, 2]])
    return mesh


def box(extents=(0.08, 0.06, 0.12)):
    """A rectangular box (a carton), side lengths ``extents`` in metres."""
    return _on_floor(trimesh.creation.box(extents=extents))


def cylinder(radius=0.03, height=0.12, sections=SECTIONS):
    """An upright cylinder (a drinks can)."""
    return _on_floor(trimesh.creation.cylinder(radius=radius, height=height, sections=sections))


def bottle(radius=0.035, height=0.24, neck_radius=0.014, cap_radius=0.016):
    """A plastic drinks bottle: body, conical shoulder, neck and cap (about 0.8 l enclosed)."""
    shoulder, neck_top = 0.66 * height, 0.9 * height
    profile = [(0, 0), (radius - 0.003, 0), (radius, 0.003), (radius, shoulder),
               (neck_radius, 0.85 * height), (neck_radius, neck_top),
               (cap_radius, neck_top), (cap_radius, height), (0, height)]
    return _revolve(profile)


def jar(radius=0.0425, height=0.13, lid_radius=0.044, lid_height=0.015):
    """A glass jar with a slightly wider screw lid."""
    body = height - lid_height
    profile = [(0, 0), (radius - 0.004, 0), (radius, 0.004), (radius, body - 0.008),
               (radius - 0.004, body), (lid_radius, body), (lid_radius, height), (0, height)]
    return _revolve(profile)


def bowl(radius=0.08, height=0.07, foot_radius=0.04, wall=0.005, n=16):
    """An open bowl (concave): a curved wall of thickness ``wall`` on a flat foot."""
    t = np.linspace(0.0, 1.0, n)
    # The wall bulges outwards like a quarter ellipse from the foot to the rim.
    outer_r = foot_radius + (radius - foot_radius) * np.sin(t * np.pi / 2)
    outer_z = wall + (height - wall) * (1 - np.cos(t * np.pi / 2))
    inner_r = np.maximum(outer_r[::-1] - wall, 0.0)
    inner_z = np.maximum(outer_z[::-1], 2 * wall)
    profile = ([(0, 0), (foot_radius, 0)] + list(zip(outer_r, outer_z))
               + list(zip(inner_r[:-1], inner_z[:-1])) + [(0, 2 * wall)])
    return _revolve(profile)


def lemon(length=0.075, diameter=0.056, n=24):
    """A lemon lying on its side: a spheroid with short pointed tips, long axis along x."""
    t = np.linspace(0.0, np.pi, n)
    half = length / 2
    # The sin^0.8 profile sharpens the poles a little, like the fruit's tips.
    r = (diameter / 2) * np.sin(t) ** 0.8
    z = -half * np.cos(t)
    r[0] = r[-1] = 0.0
    mesh = _revolve(np.column_stack([r, z]), sections=32)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return _on_floor(mesh)


def toaster(extents=(0.27, 0.16, 0.19)):
    """A two-slice toaster's housing as a box (slots not modelled: grasps are on the outside)."""
    return box(extents)


def camera(body=(0.13, 0.075, 0.095), lens_radius=0.035, lens_length=0.06):
    """A camera: a box body and a cylindrical lens on its front (+y) face.

    The two closed bodies touch on the front face without overlapping, so the mass properties of
    the union are exact and each body is one convex part.
    """
    housing = trimesh.creation.box(extents=body)
    housing.apply_translation([0, 0, body[2] / 2])
    lens = trimesh.creation.cylinder(radius=lens_radius, height=lens_length, sections=SECTIONS)
    lens.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0]))
    lens.apply_translation([0, body[1] / 2 + lens_length / 2, body[2] / 2])
    return _on_floor(trimesh.util.concatenate([housing, lens]))
