import numpy as np

from graspq_core.metrics.inputs import as_grasp_input
from graspq_core.metrics.parallel import pack, unpack


def test_pack_round_trip(random_grasp):
    rng = np.random.default_rng(0)
    items = [random_grasp(rng, 3), random_grasp(rng, 5, with_hand=False), random_grasp(rng, 2),
             dict(random_grasp(rng, 4), contact_joints=None, area_max=None)]
    grasps = [as_grasp_input(item) for item in items]
    for a, b in zip(grasps, unpack(pack(grasps))):
        for name in ('points', 'normals', 'center', 'joint_origin', 'joint_axis',
                     'joint_revolute', 'joint_position', 'joint_lower', 'joint_upper',
                     'contact_joints'):
            x, y = getattr(a, name), getattr(b, name)
            assert (x is None and y is None) or np.array_equal(x, y), name
        assert (a.distance_max, a.area_max, a.volume_max, a.friction, a.cone_edges) == (
            b.distance_max, b.area_max, b.volume_max, b.friction, b.cone_edges)
    assert unpack(pack([])) == []


def test_guided_chunks_cover_the_batch_and_shrink():
    from graspq_core.metrics.parallel import chunk_bounds
    bounds = chunk_bounds(1000, 2)
    assert bounds[0][0] == 0 and bounds[-1][1] == 1000
    assert all(a[1] == b[0] for a, b in zip(bounds, bounds[1:]))
    sizes = [b - a for a, b in bounds]
    assert sizes == sorted(sizes, reverse=True) and sizes[-1] <= 8
    assert chunk_bounds(10, 2, size=4) == [(0, 4), (4, 8), (8, 10)]
