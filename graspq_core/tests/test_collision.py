"""Collision geometry of detailed meshes, and contacts projected onto the original surface."""

import numpy as np
import pytest
import trimesh

from graspq_core.closure import close_candidate, closure_world
from graspq_core.closure.projection import SurfaceIndex, project_contacts
from graspq_core.errors import InputError
from graspq_core.execution.handmade import top_down_candidate
from graspq_core.hands import load_hand
from graspq_core.objects import make_object
from graspq_core.objects.collision import CollisionSettings, collision_geometry
from graspq_core.objects.scans import detailed_sphere, scan_mesh
from graspq_core.types import Contact

SMALL = CollisionSettings(max_faces=1000)   # a 5,120-face sphere counts as detailed


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv('GRASPQ_CACHE', str(tmp_path_factory.getbasetemp() / 'collision_cache'))


def test_surface_index_matches_trimesh_closest_point():
    rng = np.random.default_rng(0)
    for mesh in (detailed_sphere(1280), trimesh.creation.box(extents=(0.1, 0.05, 0.2)),
                 trimesh.creation.cylinder(radius=0.03, height=0.2, sections=24)):
        points = rng.uniform(-0.12, 0.12, size=(300, 3))
        ours = SurfaceIndex(mesh.vertices, mesh.faces).closest(points)[2]
        theirs = trimesh.proximity.closest_point(mesh, points)[1]
        assert np.allclose(ours, theirs, atol=1e-9)


def test_projection_keeps_a_contact_on_its_side_of_a_thin_wall():
    slab = trimesh.creation.box(extents=(0.1, 0.1, 0.002))          # 2 mm wall
    # a contact 1.4 mm above the bottom face (0.4 mm above the top one would be closer to the
    # top), normal into the wall from below (+z): it belongs on the bottom face
    contact = Contact(point=np.array([0.0, 0.0, 0.0004]), normal=np.array([0.0, 0.0, 1.0]))
    moved, = project_contacts(slab, [contact], reach=0.003)
    assert moved.point[2] == pytest.approx(-0.001)
    assert np.allclose(moved.normal, [0.0, 0.0, 1.0])


def test_detailed_mesh_is_decimated_within_tolerance_and_cached():
    mesh = detailed_sphere(5000)
    geometry = collision_geometry(mesh, SMALL)
    assert not geometry.exact and geometry.info['static']['faces'] <= 1000
    assert 0 < geometry.deviation <= SMALL.tolerance
    assert geometry.static_mesh.is_watertight
    again = collision_geometry(mesh, SMALL)
    assert again.static_path == geometry.static_path and again.info == geometry.info
    # another mesh, or other settings, give other files; a small mesh is used as it is
    assert collision_geometry(detailed_sphere(5000, radius=0.05), SMALL).static_path \
        != geometry.static_path
    assert collision_geometry(mesh, CollisionSettings(max_faces=1000, tolerance=5e-4)) \
        .static_path != geometry.static_path
    assert collision_geometry(detailed_sphere(320)).exact
    with pytest.raises(InputError, match='tolerance'):
        CollisionSettings(tolerance=-1.0).validate()


def test_closure_contacts_are_projected_onto_the_original_mesh():
    # a 12 cm ball, heavy: the fingers reach round it before the table and do not roll it away
    mesh = detailed_sphere(5000, radius=0.06)
    obj = make_object(mesh, mass=3.0, id='sphere5k')
    obj.collision_settings = SMALL
    hand = load_hand('barrett')
    with closure_world(obj, hand) as world:
        candidate = top_down_candidate(world, 0, standoff=0.01)
    candidate.approach = {'standoff': 0.01}
    r = close_candidate(obj, hand, candidate, 0)
    assert r.status == 'ok' and len(r.grasp.contacts) >= 3
    index = SurfaceIndex(mesh.vertices, mesh.faces)
    points = np.array([c.point for c in r.grasp.contacts])
    _, faces, distance = index.closest(points)
    assert distance.max() < 1e-9                                    # on the original surface
    for c, f in zip(r.grasp.contacts, faces):
        assert np.allclose(c.normal, -index.normals[f])             # its face's inward normal
    # within the documented tolerance of where the simplified mesh was touched: the static
    # mesh's deviation plus the contact distance plus the merge of a link's points
    radial = np.linalg.norm(points, axis=1)
    assert np.all(np.abs(radial - 0.06) < 1e-3)
    assert r.metrics is not None


def test_scan_mesh_is_dense_closed_and_noisy():
    mesh = scan_mesh('bottle', faces=20000, noise=1e-4, seed=3)
    assert 18000 <= len(mesh.faces) <= 22000
    assert mesh.is_watertight and mesh.volume > 0
    assert mesh.bounds[0, 2] == pytest.approx(0.0)
    assert np.allclose(mesh.extents, [0.0705, 0.0705, 0.2405], atol=0.002)
    with pytest.raises(InputError, match='kind'):
        scan_mesh('teapot')


def test_resting_poses_of_a_detailed_mesh_come_from_bounded_geometry():
    from graspq_core.objects import load_object
    assert load_object('bottle').resting_geometry()[1] == 'mesh'    # built-ins: as before
    # many faces, a small hull: the hull itself, the same poses as the full mesh
    box = trimesh.creation.box((0.06, 0.08, 0.12))
    for _ in range(5):
        box = box.subdivide()
    assert len(box.faces) > 4000
    obj = make_object(box, mass=0.2, id='fine_box')
    geometry, what = obj.resting_geometry()
    assert what == 'hull' and len(geometry.faces) <= 4000
    _, full = trimesh.poses.compute_stable_poses(box, center_mass=obj.center_of_mass, sigma=0.0,
                                                 n_samples=1)
    assert np.allclose(sorted(p for _, p in obj.stable_poses()), sorted(full))
    # many faces and a large hull: the hull of the static collision mesh
    ball = make_object(detailed_sphere(5000), mass=0.1, id='fine_ball')
    geometry, what = ball.resting_geometry()
    assert what == 'collision' and len(geometry.faces) <= 4000
    poses = ball.stable_poses()
    assert len(poses) <= len(geometry.faces)
    assert np.isclose(sum(p for _, p in poses), 1.0)
    for matrix, _ in poses[:5]:   # the mesh itself rests on the table, its COM above the origin
        placed = ball.mesh.vertices @ matrix[:3, :3].T + matrix[:3, 3]
        assert abs(placed[:, 2].min()) < 1e-12
        assert np.allclose((matrix[:3, :3] @ ball.center_of_mass + matrix[:3, 3])[:2], 0.0)
