"""Files that pybullet loads: the object mesh and its convex parts as cached Wavefront OBJ files.

pybullet's ``createCollisionShape(GEOM_MESH, fileName=...)`` turns every ``o`` group of an OBJ
file into one convex hull for a dynamic body; a concave triangle mesh
(``flags=GEOM_FORCE_CONCAVE_TRIMESH``) is only valid for fixed bodies. So each object gets two
files: the mesh itself (one group), and its
convex parts (one group per part), which is what a body dropped free on a table needs.

Files are named by a hash of the mesh, written atomically (parallel workers may race to write the
same file) and kept in :func:`cache_dir`.
"""

import contextlib
import hashlib
import os
import sys
import tempfile
from pathlib import Path
from typing import cast

import numpy as np
import trimesh

#: V-HACD voxel resolution: 5e4 keeps one decomposition to a few seconds on a laptop core while
#: resolving walls of a few millimetres on hand-sized objects.
VHACD_RESOLUTION = 50000


def cache_dir():
    """The cache directory: ``$GRASPQ_CACHE``, else ``$XDG_CACHE_HOME/graspq``, else
    ``~/.cache/graspq``; created if missing."""
    root = os.environ.get('GRASPQ_CACHE')
    if not root:
        xdg = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
        root = os.path.join(xdg, 'graspq')
    path = Path(root)
    path.mkdir(parents=True, exist_ok=True)
    return path


def mesh_key(mesh):
    """A short hex digest of a mesh's vertices and faces (identical meshes share cache files)."""
    digest = hashlib.sha1()
    digest.update(np.ascontiguousarray(mesh.vertices, dtype='<f8').tobytes())
    digest.update(np.ascontiguousarray(mesh.faces, dtype='<i8').tobytes())
    return digest.hexdigest()[:16]


def obj_text(parts):
    """Wavefront OBJ text with one ``o`` group per mesh.

    Parameters
    ----------
    parts : list of trimesh.Trimesh

    Returns
    -------
    str
    """
    lines = ['# graspq object mesh, metres']
    offset = 1
    for index, part in enumerate(parts):
        lines.append(f'o part_{index}')
        lines.extend(f'v {x:.9g} {y:.9g} {z:.9g}' for x, y, z in part.vertices)
        lines.extend(f'f {a + offset} {b + offset} {c + offset}' for a, b, c in part.faces)
        offset += len(part.vertices)
    return '\n'.join(lines) + '\n'


def _write_atomic(path, text):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix='.tmp')
    with os.fdopen(fd, 'w') as handle:
        handle.write(text)
    os.replace(tmp, path)


def mesh_file(mesh):
    """Path of a cached OBJ holding ``mesh`` as a single group (written if absent)."""
    path = cache_dir() / f'{mesh_key(mesh)}.obj'
    if not path.exists():
        _write_atomic(path, obj_text([mesh]))
    return str(path)


@contextlib.contextmanager
def _quiet_stdout():
    # V-HACD prints its progress from C++ straight to file descriptor 1, which would corrupt
    # ``--json`` output; redirect the descriptor, not just sys.stdout.
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, 'w') as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def vhacd_parts(mesh):
    """Approximate convex decomposition with pybullet's V-HACD.

    Parameters
    ----------
    mesh : trimesh.Trimesh, watertight

    Returns
    -------
    list of trimesh.Trimesh, convex
    """
    import pybullet
    with tempfile.TemporaryDirectory(dir=cache_dir()) as tmp:
        src, dst, log = (os.path.join(tmp, name) for name in ('in.obj', 'out.obj', 'log.txt'))
        with open(src, 'w') as handle:
            handle.write(obj_text([mesh]))
        with _quiet_stdout():
            pybullet.vhacd(src, dst, log, resolution=VHACD_RESOLUTION)
        # trimesh may merge the output's groups into one geometry; the hulls are disjoint
        # vertex sets, so splitting by connectivity recovers them.
        # force='mesh' makes the result one Trimesh
        loaded = cast(trimesh.Trimesh, trimesh.load(dst, force='mesh', process=True))
        pieces = loaded.split(only_watertight=False)
    parts = [piece.convex_hull for piece in pieces if len(piece.faces) >= 4]
    return parts or [mesh.convex_hull]


def convex_parts(mesh):
    """Convex pieces whose union approximates ``mesh``, with how they were obtained.

    A convex mesh is its own single part; a mesh made of several closed bodies (the shape of
    pybullet_data's pre-decomposed meshes) uses the convex hull of each body; anything else goes
    through :func:`vhacd_parts`.

    Returns
    -------
    parts : list of trimesh.Trimesh
    method : {'convex', 'bodies', 'vhacd'}
    """
    if mesh.body_count == 1 and mesh.is_convex:
        return [mesh], 'convex'
    if mesh.body_count > 1:
        bodies = mesh.split(only_watertight=False)
        if all(body.is_watertight for body in bodies):
            return [body.convex_hull for body in bodies], 'bodies'
    return vhacd_parts(mesh), 'vhacd'


def convex_parts_file(mesh):
    """Path of a cached OBJ with one group per convex part of ``mesh`` (computed if absent)."""
    path = cache_dir() / f'{mesh_key(mesh)}_parts.obj'
    if not path.exists():
        parts, _ = convex_parts(mesh)
        _write_atomic(path, obj_text(parts))
    return str(path)
