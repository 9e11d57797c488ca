"""Reading user meshes (OBJ, STL, PLY): validation and the repairs trimesh can do safely.

Safe repairs are the ones that do not invent geometry beyond closing tiny gaps: merging duplicate
vertices, dropping degenerate / duplicate faces and unused vertices, making the winding consistent
and the normals point outwards, and filling holes that a single triangle or quad closes. A mesh
that is still open after that is rejected: guessing a surface for a larger hole would change the
object's volume, mass properties and grasp contacts in ways nobody asked for.
"""

from pathlib import Path

import numpy as np
import trimesh

from graspq_core.errors import InputError
from graspq_core.files import check_input_file

SUFFIXES = ('.obj', '.stl', '.ply')
#: Largest mesh file read, bytes.
MAX_MESH_BYTES = 256 * 2 ** 20
#: Size limits of a graspable object, metres (largest bounding-box side).
MAX_SIZE = 2.0
MIN_SIZE = 0.01


def _check_format(path):
    """Refuse files that are not what their suffix says before trimesh guesses (it tries text
    encodings with a module that is not installed, and reports that instead)."""
    try:
        size = path.stat().st_size
        with open(path, 'rb') as f:
            head = f.read(84)
            if path.suffix.lower() == '.obj':
                f.seek(0)
                f.read(MAX_MESH_BYTES + 1).decode('utf-8')
    except UnicodeDecodeError:
        raise InputError(f'{path}: not an OBJ mesh (OBJ is UTF-8 text)') from None
    except OSError as exc:
        raise InputError(f'{path}: cannot read mesh ({exc.strerror})') from None
    if size > MAX_MESH_BYTES:
        raise InputError(f'{path}: mesh file larger than {MAX_MESH_BYTES // 2 ** 20} MiB')
    suffix = path.suffix.lower()
    if suffix == '.ply' and not head.startswith(b'ply'):
        raise InputError(f'{path}: not a PLY mesh (no "ply" header)')
    if suffix == '.stl':
        binary = len(head) == 84 and size == 84 + 50 * int.from_bytes(head[80:84], 'little')
        if not binary:
            try:
                ascii_stl = head.lstrip().startswith(b'solid') and (
                    path.read_bytes().decode('ascii') is not None)
            except UnicodeDecodeError:
                ascii_stl = False
            if not ascii_stl:
                raise InputError(f'{path}: not an STL mesh (neither binary STL of the right '
                                 'size nor ASCII STL)')


def read_mesh(path, scale=1.0):
    """Load a mesh file as one triangle mesh in metres, without processing it.

    Parameters
    ----------
    path : str or Path, an ``.obj``, ``.stl`` or ``.ply`` file
    scale : float, multiplies the file's coordinates (``0.001`` for millimetres)

    Returns
    -------
    trimesh.Trimesh
    """
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise InputError(f'{path}: unsupported mesh format {path.suffix!r} (use OBJ, STL or PLY)')
    if not path.exists():
        raise InputError(f'{path}: no such mesh file')
    check_input_file(path, 'mesh')
    if not np.isfinite(scale) or scale <= 0:
        raise InputError(f'mesh scale must be a positive number, got {scale}')
    _check_format(path)
    try:
        mesh = trimesh.load(str(path), force='mesh', process=False)
    except Exception as exc:  # noqa: BLE001 - trimesh raises many types for corrupt files
        reason = str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__
        raise InputError(f'{path}: not a readable {path.suffix[1:].upper()} mesh '
                         f'({reason})') from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputError(f'{path}: mesh is empty (no faces)')
    if not np.all(np.isfinite(mesh.vertices)):
        raise InputError(f'{path}: mesh has non-finite vertex coordinates')
    if scale != 1.0:
        mesh.apply_scale(scale)
    return mesh


def repair_mesh(mesh):
    """Apply the safe repairs in place and say which ones changed something.

    Parameters
    ----------
    mesh : trimesh.Trimesh

    Returns
    -------
    list of str, one short note per repair that changed the mesh
    """
    notes = []
    n_vertices, n_faces = len(mesh.vertices), len(mesh.faces)
    mesh.merge_vertices()
    if len(mesh.vertices) < n_vertices:
        notes.append(f'merged {n_vertices - len(mesh.vertices)} duplicate vertices')
    keep = mesh.nondegenerate_faces() & _unique_faces_mask(mesh)
    if not keep.all():
        mesh.update_faces(keep)
        notes.append(f'removed {int((~keep).sum())} degenerate or duplicate faces')
    n_vertices = len(mesh.vertices)
    mesh.remove_unreferenced_vertices()
    if len(mesh.vertices) < n_vertices:
        notes.append(f'removed {n_vertices - len(mesh.vertices)} unreferenced vertices')
    if not mesh.is_watertight:
        before = len(mesh.faces)
        trimesh.repair.fill_holes(mesh)
        if len(mesh.faces) > before:
            notes.append(f'filled small holes with {len(mesh.faces) - before} faces')
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
        notes.append('made face winding consistent')
    if mesh.is_watertight and mesh.volume < 0:
        mesh.invert()
        notes.append('flipped inverted normals outwards')
    if len(mesh.faces) != n_faces and not notes:
        notes.append('cleaned faces')
    return notes


def _unique_faces_mask(mesh):
    mask = np.zeros(len(mesh.faces), dtype=bool)
    mask[trimesh.grouping.unique_rows(np.sort(mesh.faces, axis=1))[0]] = True
    return mask


def validate_mesh(mesh, name='mesh'):
    """Raise :class:`InputError` unless ``mesh`` is a closed solid of graspable size.

    Parameters
    ----------
    mesh : trimesh.Trimesh, metres
    name : str, used in the message
    """
    if len(mesh.faces) == 0:
        raise InputError(f'{name}: mesh is empty (no faces)')
    if not mesh.is_watertight:
        open_edges = _open_edge_count(mesh)
        raise InputError(f'{name}: mesh is not watertight after safe repair ({open_edges} open '
                         f'edges); close it in a mesh editor')
    if not mesh.is_winding_consistent or mesh.volume <= 0:
        raise InputError(f'{name}: mesh does not enclose a positive volume')
    size = float(mesh.extents.max())
    if size > MAX_SIZE:
        raise InputError(f'{name}: largest dimension {size:.3g} m exceeds {MAX_SIZE} m '
                         f'(mesh units must be metres; pass a scale such as 0.001 for mm)')
    if size < MIN_SIZE:
        raise InputError(f'{name}: largest dimension {size:.3g} m is below {MIN_SIZE} m '
                         f'(mesh units must be metres)')


def _open_edge_count(mesh):
    # An edge used by exactly one face borders a hole.
    edges = mesh.edges_sorted
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return int((counts == 1).sum())


def load_mesh(path, scale=1.0):
    """Read, repair and validate a user mesh.

    Returns
    -------
    mesh : trimesh.Trimesh, metres, watertight
    repairs : list of str
    """
    mesh = read_mesh(path, scale)
    repairs = repair_mesh(mesh)
    validate_mesh(mesh, name=str(path))
    return mesh, repairs
