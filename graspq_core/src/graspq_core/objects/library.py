"""The built-in objects and :func:`load_object`.

Two kinds of built-ins, each with a ``light`` and a ``heavy`` variant (the thesis lifted the same
objects at two weights, Table 5.17):

* primitives with real-world sizes after the thesis's objects (:mod:`.primitives`);
* meshes shipped in ``pybullet_data`` (the duck, teddy, mug, bunny and twelve ``random_urdfs``
  shapes), at the scale of their URDF, turned into their most probable resting pose.

Masses are documented per object in ``docs/objects-and-candidates.md``.
"""

import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import trimesh

from graspq_core.errors import InputError, UnknownNameError
from graspq_core.objects import primitives
from graspq_core.objects.meshes import load_mesh, validate_mesh
from graspq_core.objects.model import ObjectModel, make_object

VARIANTS = ('light', 'heavy')
DEFAULT_VARIANT = 'light'
#: Densities (kg/m^3) of the random_urdfs shapes: softwood-like and solid-resin-like.
BLOB_DENSITY = {'light': 400.0, 'heavy': 1200.0}
BLOB_INDICES = (0, 3, 6, 9, 14, 16, 22, 25, 39, 45, 49, 52)


@dataclass(frozen=True)
class Builtin:
    """How to build one built-in object.

    ``masses`` maps variant -> kg; ``densities`` maps variant -> kg/m^3 (one of them is set).
    ``mesh`` is the builder's name: a function of :mod:`.primitives` or ``'pybullet:<file>'``.
    ``up`` is the mesh axis ('x', 'y', 'z') that points up in the object's natural pose; None
    rests the mesh in its most probable stable pose (for shapes without a natural up).
    """

    id: str
    description: str
    mesh: str
    scale: float = 1.0
    masses: dict = field(default_factory=dict)
    densities: dict = field(default_factory=dict)
    up: str | None = None


def _catalogue():
    items = [
        Builtin('bottle', 'drinks bottle 7 x 24 cm; empty-ish / full (thesis Table 5.17)', 'bottle',
                masses={'light': 0.1815, 'heavy': 0.7265}),
        Builtin('toaster', 'two-slice toaster housing 27 x 16 x 19 cm (thesis Table 5.17)',
                'toaster', masses={'light': 0.527, 'heavy': 0.8855}),
        Builtin('bowl', 'open bowl 16 cm wide, 7 cm high; plastic / ceramic', 'bowl',
                masses={'light': 0.12, 'heavy': 0.45}),
        Builtin('jar', 'glass jar with lid 8.8 x 13 cm; empty / filled with jam', 'jar',
                masses={'light': 0.25, 'heavy': 0.60}),
        Builtin('lemon', 'lemon 7.5 x 5.6 cm lying on its side; small / large fruit', 'lemon',
                masses={'light': 0.09, 'heavy': 0.13}),
        Builtin('camera', 'camera body 13 x 7.5 x 9.5 cm with a 6 cm lens; compact / DSLR',
                'camera', masses={'light': 0.35, 'heavy': 0.85}),
        Builtin('box', 'carton 8 x 6 x 12 cm; empty / filled', 'box',
                masses={'light': 0.10, 'heavy': 0.50}),
        Builtin('cylinder', 'drinks can 6 x 12 cm; empty / full', 'cylinder',
                masses={'light': 0.03, 'heavy': 0.37}),
        Builtin('duck', 'rubber duck (pybullet_data duck_vhacd.obj, scale 0.05); hollow / solid',
                'pybullet:duck_vhacd.obj', 0.05, masses={'light': 0.04, 'heavy': 0.16}, up='y'),
        Builtin('teddy', 'small teddy bear (pybullet_data teddy2_VHACD_CHs.obj, scale 0.1); '
                'plush / weighted', 'pybullet:teddy2_VHACD_CHs.obj', 0.1,
                masses={'light': 0.03, 'heavy': 0.09}, up='z'),
        Builtin('mug', 'mug 8 x 10 cm, opening closed by its collision hulls (pybullet_data '
                'objects/mug_col.obj); empty / full', 'pybullet:objects/mug_col.obj', 1.0,
                masses={'light': 0.30, 'heavy': 0.60}, up='z'),
        Builtin('bunny', 'Stanford bunny figurine 20 cm (pybullet_data bunny.obj, scale 0.1); '
                'hollow / solid ceramic', 'pybullet:bunny.obj', 0.1,
                masses={'light': 0.25, 'heavy': 0.80}, up='y'),
    ]
    for index in BLOB_INDICES:
        items.append(Builtin(
            f'blob_{index:03d}', f'random shape {index:03d} (pybullet_data random_urdfs, '
            f'scale 0.015); wood-like / resin-like density',
            f'pybullet:random_urdfs/{index:03d}/{index:03d}.obj', 0.015, densities=BLOB_DENSITY))
    return {item.id: item for item in items}


BUILTINS = _catalogue()


def list_objects():
    """Ids of the built-in objects, in catalogue order."""
    return list(BUILTINS)


def _pybullet_mesh(relative, scale):
    import pybullet_data
    path = Path(pybullet_data.getDataPath()) / relative
    mesh = trimesh.load(str(path), force='mesh', process=True)
    mesh.apply_scale(scale)
    return mesh


_UP = {'x': trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]),
       'y': trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]),
       'z': np.eye(4)}


def _canonical(mesh, up=None):
    # pybullet_data meshes have no common "up": turn the named axis up, or rest shapes without a
    # natural up in their most probable stable pose; then centre on the z axis, base at z = 0.
    if up is None:
        transforms, _ = trimesh.poses.compute_stable_poses(mesh, sigma=0.0, n_samples=1)
        mesh.apply_transform(transforms[0])
    else:
        mesh.apply_transform(_UP[up])
    bounds = mesh.bounds
    mesh.apply_translation([-(bounds[0, 0] + bounds[1, 0]) / 2,
                            -(bounds[0, 1] + bounds[1, 1]) / 2, -bounds[0, 2]])
    return mesh


@lru_cache(maxsize=64)  # the built-ins are a fixed set of 24
def _builtin_mesh(object_id):
    spec = BUILTINS[object_id]
    if spec.mesh.startswith('pybullet:'):
        mesh = _canonical(_pybullet_mesh(spec.mesh.split(':', 1)[1], spec.scale), spec.up)
    else:
        mesh = getattr(primitives, spec.mesh)()
    validate_mesh(mesh, name=object_id)
    return mesh


def builtin_mesh(object_id):
    """A fresh copy of a built-in object's mesh (metres, z up, base on z = 0)."""
    if object_id not in BUILTINS:
        raise UnknownNameError(f'unknown object {object_id!r} (known: {", ".join(BUILTINS)})')
    return _builtin_mesh(object_id).copy()


def _looks_like_path(name):
    return Path(name).suffix != '' or '/' in name or Path(name).exists()


def load_object(name: 'str | os.PathLike[str]', variant: str | None = None,
                mass: float | None = None, density: float | None = None,
                scale: float = 1.0) -> 'ObjectModel':
    """Load a built-in object by id, or a user mesh file, with its physical properties.

    Parameters
    ----------
    name : str, a built-in id (see :func:`list_objects`) or a path to an OBJ / STL / PLY file
    variant : {'light', 'heavy'} or None, built-ins only (default 'light')
    mass : float, kg, or None; overrides the variant's mass (variant becomes 'custom')
    density : float, kg/m^3, or None; alternative to ``mass``
    scale : float, user meshes only: factor from file units to metres

    Returns
    -------
    ObjectModel
    """
    name = str(name)
    if name in BUILTINS:
        spec = BUILTINS[name]
        if mass is not None or density is not None:
            if variant not in (None, 'custom'):
                raise InputError('give either a variant or a mass/density, not both')
            variant = 'custom'
        else:
            variant = variant or DEFAULT_VARIANT
            if variant not in VARIANTS:
                raise InputError(f'unknown variant {variant!r} for {name} (known: light, heavy)')
            mass = spec.masses.get(variant)
            density = None if mass is not None else spec.densities[variant]
        return make_object(builtin_mesh(name), mass=mass, density=density, id=name,
                           variant=variant, source=spec.mesh, description=spec.description)
    if not _looks_like_path(name):
        raise UnknownNameError(f'unknown object {name!r} (known: {", ".join(BUILTINS)}; '
                               f'or give a path to an OBJ, STL or PLY file)')
    if variant not in (None, 'custom'):
        raise InputError(f'variants exist only for built-in objects, not for {name}')
    if mass is None and density is None:
        raise InputError(f'{name}: a user mesh needs a mass (kg) or a density (kg/m^3)')
    mesh, repairs = load_mesh(name, scale=scale)
    return make_object(mesh, mass=mass, density=density, id=Path(name).stem, variant='custom',
                       source=str(Path(name).resolve()), description=f'user mesh {Path(name).name}',
                       repairs=repairs)


#: The shipped table of :func:`catalogue` (``graspq objects list`` reads it instead of building
#: 48 meshes; ``tests/test_objects.py`` checks it against the library).
CATALOGUE_PATH = Path(__file__).resolve().parent.parent / 'data' / 'objects.json'


def catalogue():
    """One row per built-in object, as ``graspq objects list`` shows them, computed from the
    meshes: id, description, extents (m, 4 decimals), size_class, volume (m^3), mass_light,
    mass_heavy (kg).

    Regenerate the shipped copy after changing the catalogue::

        python -c "from graspq_core.objects.library import write_catalogue; write_catalogue()"
    """
    rows = []
    for object_id in list_objects():
        light, heavy = (load_object(object_id, variant) for variant in VARIANTS)
        rows.append({'id': object_id, 'description': BUILTINS[object_id].description,
                     'extents': [round(x, 4) for x in light.extents.tolist()],
                     'size_class': light.size_class, 'volume': light.volume,
                     'mass_light': light.mass, 'mass_heavy': heavy.mass})
    return rows


def write_catalogue(path=CATALOGUE_PATH):
    """Write :func:`catalogue` to ``path`` (JSON, floats exact)."""
    import json
    Path(path).write_text(json.dumps(catalogue(), indent=1) + '\n')
