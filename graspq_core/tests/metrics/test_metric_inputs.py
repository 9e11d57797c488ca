import re

import numpy as np
import pytest

from graspq_core.errors import InputError
from graspq_core.metrics import evaluate_grasp, grasp_from_json
from graspq_core.types import Joint

POINTS = np.array([[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0]], float)


def _ok(**changes):
    kwargs = dict(points=POINTS, normals=-POINTS, center=np.zeros(3), distance_max=0.1)
    kwargs.update(changes)
    return kwargs


@pytest.mark.parametrize('changes, message', [
    (dict(normals=np.array([[1, 0, 0], [0, 0, 0], [0, 1, 0]], float)), 'normals[1] has zero'),
    (dict(points=np.array([[0, 0, np.nan]] * 3)), 'points[0] is not finite'),
    (dict(points=np.zeros((3, 2))), 'shape'),
    (dict(normals=-POINTS[:2]), 'shape'),
    (dict(points=np.zeros((0, 3)), normals=np.zeros((0, 3))), 'at least one contact'),
    (dict(center=[0, 0]), 'center'),
    (dict(distance_max=-0.1), 'distance_max must be > 0'),
    (dict(distance_max=0.0), 'distance_max must be > 0'),
    (dict(distance_max=float('nan')), 'distance_max is not finite'),
    (dict(friction=-0.1), 'friction'),
    (dict(cone_edges=2), 'cone_edges'),
    (dict(cone_edges=4.5), 'cone_edges'),
    (dict(area_max=0.0), 'area_max'),
    (dict(joints=[Joint('a', 'fixed', np.zeros(3), np.ones(3), 0, 0, 1)]), 'type'),
    (dict(joints=[Joint('a', 'revolute', np.zeros(3), np.zeros(3), 0, 0, 1)]), 'zero length'),
    (dict(joints=[Joint('a', 'revolute', np.zeros(3), np.ones(3), 0, 1, 1)]), 'below upper'),
    (dict(joints=[Joint('a', 'revolute', [0, np.nan, 0], np.ones(3), 0, 0, 1)]), 'origin'),
    (dict(joints=[Joint('a', 'revolute', np.zeros(3), np.ones(3), 0, 0, 1)],
          contact_joints=[(0,), (1,), ()]), 'not a joint index'),
    (dict(joints=[Joint('a', 'revolute', np.zeros(3), np.ones(3), 0, 0, 1)],
          contact_joints=[(0,)]), 'one entry per contact'),
])
def test_bad_input_is_one_line_input_error(changes, message):
    with pytest.raises(InputError, match=re.escape(message)) as info:
        evaluate_grasp(**_ok(**changes))
    assert '\n' not in str(info.value)


def test_normals_of_any_length_are_normalised():
    a = evaluate_grasp(**_ok())
    b = evaluate_grasp(**_ok(normals=-POINTS * 7))
    assert np.allclose(a.values, b.values, equal_nan=True)


@pytest.mark.parametrize('doc, message', [
    ({}, 'no "contacts"'),
    ({'contacts': [], 'object': {}}, 'empty'),
    ({'contacts': [{'point': [0, 0, 0]}], 'object': {}}, 'no "normal"'),
    ({'contacts': [{'point': [0, 0], 'normal': [1, 0, 0]}], 'object': {}}, 'point'),
    ({'contacts': [{'point': [0, 0, 0], 'normal': [0, 0, 0]}], 'object': {}}, 'zero length'),
    ({'contacts': [{'point': [0, 0, 0], 'normal': [1, 0, 0]}]}, 'no "object"'),
    ({'contacts': [{'point': [0, 0, 0], 'normal': [1, 0, 0]}],
      'object': {'center': [0, 0, 0], 'distance_max': 'big'}}, 'distance_max'),
    ({'contacts': [{'point': [0, 0, 0], 'normal': [1, 0, 0]}],
      'object': {'center': [0, 0, 0], 'distance_max': 1}, 'hand': {'joints': [{}]}}, 'type'),
    ({'contacts': 'x', 'object': {}}, 'array'),
])
def test_bad_json_grasps(doc, message):
    with pytest.raises(InputError, match=message):
        grasp_from_json(doc)
