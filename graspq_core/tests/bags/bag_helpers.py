"""Helpers shared by the bag tests."""

import math

import numpy as np


def assert_records_equal(a, b):
    """Field-by-field equality of two ExperimentalGrasp records (NaN == NaN; stamps to 1 ns)."""
    for name in a.__dataclass_fields__:
        x, y = getattr(a, name), getattr(b, name)
        if name == 'stamp':
            assert abs(x - y) <= 1e-9, name
        elif name in ('metrics', 'metrics_normalized'):
            assert set(x) == set(y), name
            for k in x:
                assert (math.isnan(x[k]) and math.isnan(y[k])) or x[k] == y[k], (name, k)
        elif name in ('estimated_object_pose', 'true_object_pose', 'hand_pose'):
            assert x.frame_id == y.frame_id, name
            np.testing.assert_array_equal(x.position, y.position)
            np.testing.assert_array_equal(x.quaternion, y.quaternion)
        elif name == 'contacts':
            assert len(x) == len(y)
            for c, d in zip(x, y):
                np.testing.assert_array_equal(c.point, d.point)
                np.testing.assert_array_equal(c.normal, d.normal)
                assert (c.link, tuple(c.joints), c.force) == (d.link, tuple(d.joints), d.force)
        elif isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            np.testing.assert_array_equal(x, y, err_msg=name)
        else:
            assert x == y, name
            assert type(x) is type(y) or name == 'joint_names', name
