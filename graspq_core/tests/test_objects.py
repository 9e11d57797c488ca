import json

import numpy as np
import pytest
import trimesh

from graspq_core.errors import InputError, UnknownNameError
from graspq_core.objects import BUILTINS, list_objects, load_object


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    # One cache for this module's tests, away from the user's ~/.cache.
    monkeypatch.setenv('GRASPQ_CACHE', str(tmp_path_factory.getbasetemp() / 'graspq_cache'))


def _write(mesh, path):
    mesh.export(str(path))
    return str(path)


def test_box_properties_match_closed_form():
    obj = load_object('box', 'light')
    a, b, c = 0.08, 0.06, 0.12
    m = 0.10
    assert obj.mass == pytest.approx(m)
    assert obj.volume == pytest.approx(a * b * c, rel=1e-9)
    assert np.allclose(obj.center_of_mass, [0, 0, c / 2], atol=1e-12)
    assert np.allclose(obj.center, [0, 0, c / 2], atol=1e-12)
    expected = m / 12 * np.diag([b ** 2 + c ** 2, a ** 2 + c ** 2, a ** 2 + b ** 2])
    assert np.allclose(obj.inertia, expected, rtol=1e-9, atol=1e-15)
    assert obj.distance_max == pytest.approx(0.5 * np.sqrt(a ** 2 + b ** 2 + c ** 2))
    assert np.allclose(obj.bounds, [[-a / 2, -b / 2, 0], [a / 2, b / 2, c]])
    moments, quat = obj.principal_inertia
    assert np.allclose(np.sort(moments), np.sort(np.diag(expected)))
    assert np.linalg.norm(quat) == pytest.approx(1.0)


def test_cylinder_inertia_close_to_closed_form():
    obj = load_object('cylinder', 'heavy')
    r, h, m = 0.03, 0.12, 0.37
    # 48-gon prism: a few tenths of a percent below the round cylinder.
    assert obj.inertia[2, 2] == pytest.approx(m * r ** 2 / 2, rel=0.01)
    assert obj.inertia[0, 0] == pytest.approx(m * (3 * r ** 2 + h ** 2) / 12, rel=0.01)


def test_library_has_twenty_closed_objects_with_two_weights():
    ids = list_objects()
    assert len(ids) >= 20 and len(set(ids)) == len(ids)
    for object_id in ids:
        light, heavy = load_object(object_id, 'light'), load_object(object_id, 'heavy')
        assert light.mesh.is_watertight, object_id
        assert 0 < light.mass < heavy.mass, object_id
        assert light.bounds[0, 2] == pytest.approx(0.0, abs=1e-9), object_id
        assert 0.01 < light.extents.max() < 0.5, object_id
        assert light.volume == heavy.volume


def test_thesis_weights_and_size_classes():
    assert load_object('bottle', 'light').mass == pytest.approx(0.1815)
    assert load_object('bottle', 'heavy').mass == pytest.approx(0.7265)
    assert load_object('toaster', 'light').mass == pytest.approx(0.527)
    assert load_object('toaster', 'heavy').mass == pytest.approx(0.8855)
    assert load_object('toaster').size_class == 'large'
    assert load_object('bottle').size_class == 'medium'
    assert load_object('lemon').size_class == 'small'


def test_builtin_mass_override_and_bad_names():
    assert load_object('jar', mass=1.0).variant == 'custom'
    with pytest.raises(UnknownNameError):
        load_object('no_such_object')
    with pytest.raises(InputError, match='variant'):
        load_object('jar', variant='medium')
    with pytest.raises(InputError, match='exactly one'):
        load_object('jar', mass=1.0, density=1000.0)


def test_user_stl_with_mass_and_density(tmp_path):
    path = _write(trimesh.creation.box(extents=(0.1, 0.1, 0.1)), tmp_path / 'cube.stl')
    obj = load_object(path, mass=0.3)
    assert obj.id == 'cube' and obj.variant == 'custom'
    assert obj.volume == pytest.approx(1e-3)
    # STL stores each triangle's corners separately: loading merges them.
    assert any('merged' in note for note in obj.repairs)
    dense = load_object(path, density=500.0)
    assert dense.mass == pytest.approx(0.5)
    mm = _write(trimesh.creation.box(extents=(100.0, 50.0, 20.0)), tmp_path / 'mm.ply')
    assert load_object(mm, mass=0.1, scale=0.001).extents.max() == pytest.approx(0.1)


def test_small_hole_is_filled_and_inversion_fixed(tmp_path):
    mesh = trimesh.creation.box(extents=(0.1, 0.08, 0.06))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)  # one missing triangle
    path = _write(mesh, tmp_path / 'holed.obj')
    obj = load_object(path, mass=0.2)
    assert obj.mesh.is_watertight
    assert obj.volume == pytest.approx(0.1 * 0.08 * 0.06)
    assert any('filled' in note for note in obj.repairs)
    inverted = trimesh.creation.box(extents=(0.1, 0.08, 0.06))
    inverted.invert()
    obj = load_object(_write(inverted, tmp_path / 'inverted.obj'), mass=0.2)
    assert obj.volume > 0
    assert any('flipped' in note for note in obj.repairs)


def test_bad_meshes_are_rejected_with_one_line(tmp_path):
    empty = tmp_path / 'empty.obj'
    empty.write_text('# nothing here\n')
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=0.05)
    # Dropping the faces around a vertex opens a pentagonal hole: too big to fill safely.
    ring = np.any(sphere.faces == 0, axis=1)
    sphere.update_faces(~ring)
    open_path = _write(sphere, tmp_path / 'open.ply')
    big = _write(trimesh.creation.box(extents=(3.0, 0.1, 0.1)), tmp_path / 'big.stl')
    tiny = _write(trimesh.creation.box(extents=(0.005, 0.005, 0.005)), tmp_path / 'tiny.stl')
    cases = {str(empty): 'empty', open_path: 'not watertight', big: 'exceeds',
             tiny: 'below', str(tmp_path / 'missing.stl'): 'no such', 'x.step': 'unsupported'}
    for path, reason in cases.items():
        with pytest.raises(InputError, match=reason) as info:
            load_object(path, mass=0.1)
        assert '\n' not in str(info.value)
    with pytest.raises(InputError, match='mass'):
        load_object(big)


def test_stable_poses_rest_on_table():
    obj = load_object('box')
    poses = obj.stable_poses(3)
    assert len(poses) == 3
    probabilities = [p for _, p in poses]
    assert probabilities == sorted(probabilities, reverse=True)
    # A box lies on one of its two largest faces most often.
    top, _ = poses[0]
    assert abs(top[:3, :3] @ [0, 1, 0])[2] == pytest.approx(1.0)
    for matrix, _ in poses:
        assert np.linalg.det(matrix[:3, :3]) == pytest.approx(1.0)
        world = trimesh.transform_points(obj.mesh.vertices, matrix)
        assert world[:, 2].min() == pytest.approx(0.0, abs=1e-9)
        com = matrix[:3, :3] @ obj.center_of_mass + matrix[:3, 3]
        assert np.allclose(com[:2], 0.0, atol=1e-9)
    assert sum(p for _, p in obj.stable_poses()) == pytest.approx(1.0, abs=1e-6)


def test_collision_files_load_in_pybullet():
    import pybullet
    client = pybullet.connect(pybullet.DIRECT)
    try:
        camera = load_object('camera')
        fixed = pybullet.createCollisionShape(pybullet.GEOM_MESH, fileName=camera.collision_path,
                                              flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH,
                                              physicsClientId=client)
        assert fixed >= 0
        parts = pybullet.createCollisionShape(pybullet.GEOM_MESH,
                                              fileName=camera.convex_parts_path,
                                              physicsClientId=client)
        body = pybullet.createMultiBody(camera.mass, parts, physicsClientId=client)
        # The camera is two convex bodies (housing and lens): two convex hulls in pybullet.
        assert len(pybullet.getCollisionShapeData(body, -1, physicsClientId=client)) == 2
        lo, hi = pybullet.getAABB(body, physicsClientId=client)
        assert np.allclose(np.subtract(hi, lo), camera.extents, atol=0.01)
    finally:
        pybullet.disconnect(client)


def test_concave_bowl_decomposition_keeps_cavity():
    bowl = load_object('bowl')
    parts = trimesh.load(bowl.convex_parts_path, force='mesh').split(only_watertight=False)
    assert len(parts) > 4
    union_bounds = np.array([np.min([p.bounds[0] for p in parts], axis=0),
                             np.max([p.bounds[1] for p in parts], axis=0)])
    assert np.allclose(union_bounds, bowl.bounds, atol=0.01)
    inside_cavity = np.array([[0.0, 0.0, 0.045]])
    assert not any(p.contains(inside_cavity)[0] for p in parts)
    assert bowl.mesh.convex_hull.contains(inside_cavity)[0]


def test_cli_objects_list_and_show(capsys):
    from graspq_core.cli import main
    assert main(['objects', 'list', '--json']) == 0
    rows = json.loads(capsys.readouterr().out)
    assert len(rows) == len(BUILTINS) >= 20
    assert {'id', 'mass_light', 'mass_heavy', 'size_class'} <= set(rows[0])
    assert main(['objects', 'show', 'bottle', '--variant', 'heavy', '--json']) == 0
    info = json.loads(capsys.readouterr().out)
    assert info['mass'] == pytest.approx(0.7265) and info['id'] == 'bottle'
    assert main(['objects', 'show', 'nonexistent']) == 2
    assert 'unknown object' in capsys.readouterr().err


@pytest.mark.parametrize('object_id', ['duck', 'bottle'])
def test_most_stable_pose_rests_in_pybullet(object_id):
    # Drop the convex-part body in its most probable resting pose onto a plane: it must stay put.
    import pybullet
    from scipy.spatial.transform import Rotation
    obj = load_object(object_id)
    matrix, _ = obj.stable_poses(1)[0]
    client = pybullet.connect(pybullet.DIRECT)
    try:
        pybullet.setGravity(0, 0, -9.81, physicsClientId=client)
        plane = pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=client)
        pybullet.createMultiBody(0, plane, physicsClientId=client)
        shape = pybullet.createCollisionShape(pybullet.GEOM_MESH, fileName=obj.convex_parts_path,
                                              physicsClientId=client)
        moments, axes = obj.principal_inertia
        body = pybullet.createMultiBody(
            obj.mass, shape, basePosition=matrix[:3, 3] + [0, 0, 0.002],
            baseOrientation=Rotation.from_matrix(matrix[:3, :3]).as_quat(),
            baseInertialFramePosition=obj.center_of_mass, baseInertialFrameOrientation=axes,
            physicsClientId=client)
        pybullet.changeDynamics(body, -1, localInertiaDiagonal=moments.tolist(),
                                physicsClientId=client)
        for _ in range(480):
            pybullet.stepSimulation(physicsClientId=client)
        # pybullet reports the pose of the inertial (principal-axes, COM) frame.
        position, quaternion = pybullet.getBasePositionAndOrientation(body, physicsClientId=client)
        start = Rotation.from_matrix(matrix[:3, :3]) * Rotation.from_quat(axes)
        turned = (Rotation.from_quat(quaternion) * start.inv()).magnitude()
        assert turned < 0.1
        com = matrix[:3, :3] @ obj.center_of_mass + matrix[:3, 3]
        assert np.linalg.norm(np.subtract(position, com)) < 0.01
    finally:
        pybullet.disconnect(client)


def test_stable_poses_merge_near_gravity_vectors():
    cylinder = load_object('cylinder')
    every = cylinder.stable_poses()
    assert len(every) > 40  # one per facet of the 48-gon, plus the two ends
    distinct = cylinder.stable_poses(min_angle=0.3)
    assert len(distinct) < len(every) / 3
    assert sum(p for _, p in distinct) == pytest.approx(sum(p for _, p in every))
    ups = np.array([m[2, :3] for m, _ in distinct])
    cosines = ups @ ups.T - 2 * np.eye(len(ups))
    assert cosines.max() <= np.cos(0.3) + 1e-12
