"""Shared grasps for the metrics tests: closed-form layouts and a random-grasp factory."""

import numpy as np
import pytest

from graspq_core.types import Joint


def _equilateral(radius=1.0, z=0.0):
    angles = np.radians([90.0, 210.0, 330.0])
    points = np.stack([np.cos(angles), np.sin(angles), np.full(3, z / radius)], axis=1) * radius
    normals = -points.copy()
    normals[:, 2] = 0.0
    return points, normals / np.linalg.norm(normals, axis=1, keepdims=True)


@pytest.fixture
def equilateral():
    """Factory: three contacts at 120 degrees on a circle about the origin, normals inwards."""
    return _equilateral


@pytest.fixture
def tetrahedron():
    """Four contacts on the unit sphere at a regular tetrahedron's vertices, normals inwards."""
    points = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float) / np.sqrt(3)
    return points, -points


def random_grasp_kwargs(rng, n_contacts, with_hand=True):
    """Keyword arguments of evaluate_grasp for a random grasp with a finger chain per contact."""
    axes = rng.uniform(0.03, 0.1, 3)
    center = rng.uniform(-0.3, 0.3, 3)
    direction = rng.normal(size=(n_contacts, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    surface = direction * axes
    normals = -surface / axes ** 2
    normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    normals = normals + rng.normal(scale=0.1, size=normals.shape)
    kwargs = dict(points=center + surface, normals=normals, center=center,
                  distance_max=float(np.linalg.norm(axes)), area_max=0.01, volume_max=5.0)
    if with_hand:
        palm = center - np.array([0.0, 0.0, 2.0 * axes.max()])
        joints, contact_joints = [], []
        for i in range(n_contacts):
            tip = center + surface[i]
            chain = []
            for frac in (0.3, 0.7):
                joints.append(Joint(f'j{i}{frac}', 'revolute', palm + frac * (tip - palm),
                                    np.cross(tip - palm, rng.normal(size=3)),
                                    float(rng.uniform(0.0, 1.0)), 0.0, 1.0))
                chain.append(len(joints) - 1)
            contact_joints.append(tuple(chain))
        kwargs.update(joints=joints, contact_joints=contact_joints)
    return kwargs


@pytest.fixture
def random_grasp():
    """Factory: ``random_grasp(rng, n_contacts, with_hand=True)`` -> evaluate_grasp kwargs."""
    return random_grasp_kwargs
