"""Headless pictures of a closed grasp: pybullet's TinyRenderer (no display needed), with the
contacts drawn on top as red dots and their normals as green segments (drawn over the picture,
since the contacts themselves are hidden between finger and object)."""

import numpy as np
import pybullet as pb

from graspq_core.files import save_figure


def _camera(result, obj, yaw, pitch, distance, world_from_object):
    center = world_from_object[:3, :3] @ np.asarray(obj.center, dtype=float) \
        + world_from_object[:3, 3]
    distance = distance or 3.0 * float(obj.distance_max)
    if yaw is not None:
        return pb.computeViewMatrixFromYawPitchRoll(center.tolist(), distance, yaw,
                                                    -30.0 if pitch is None else pitch, 0, 2)
    # look across the approach axis, from slightly above, so fingers and object both show
    approach = np.array([1.0, 0.0, 0.0])
    if result.grasp is not None and result.grasp.hand_pose is not None:
        approach = world_from_object[:3, :3] @ result.grasp.hand_pose.matrix()[:3, 2]
    side = np.cross(approach, [0.0, 0.0, 1.0])
    if np.linalg.norm(side) < 1e-3:
        side = np.array([1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    elevation = np.radians(25.0 if pitch is None else -pitch)
    eye_dir = np.cos(elevation) * side + np.sin(elevation) * np.array([0.0, 0.0, 1.0])
    return pb.computeViewMatrix((center + distance * eye_dir).tolist(), center.tolist(),
                                [0.0, 0.0, 1.0])


def project(points, view, proj, width, height):
    """Pixel coordinates of world points.

    Parameters
    ----------
    points : (n, 3) float, m
    view, proj : 16 floats, pybullet's column-major matrices

    Returns
    -------
    (n, 2) float, pixels (x right, y down)
    """
    v = np.asarray(view, dtype=float).reshape(4, 4, order='F')
    p = np.asarray(proj, dtype=float).reshape(4, 4, order='F')
    homog = np.c_[np.atleast_2d(points), np.ones(len(np.atleast_2d(points)))]
    clip = homog @ (p @ v).T
    ndc = clip[:, :3] / clip[:, 3:4]
    return np.c_[(ndc[:, 0] + 1) / 2 * width, (1 - ndc[:, 1]) / 2 * height]


def render_grasp(result, obj, path, client=None, size=(640, 480), yaw=None, pitch=None,
                 distance=None, normal_length=0.02, world_from_object=None):
    """Render the scene of the last closure (hand as closed, object, contacts) to a PNG.

    Parameters
    ----------
    result : ClosureResult, the closure just made in ``client`` (its hand is still in place)
    obj : ObjectModel
    path : str, PNG file to write
    client : int or None, the closure's client (default: the one in ``result.info``)
    size : (width, height) pixels
    yaw, pitch : float or None, degrees; None looks across the approach axis from 25 deg above
    distance : float or None, m, camera to object centre (default: 3 x distance_max)
    normal_length : float, m, length of the drawn normals
    world_from_object : (4, 4) float or None, where the closure's world has the object (its
        contacts and hand pose are in the object frame); None: the object frame is the world's

    Returns
    -------
    (height, width, 3) uint8, the picture without the contact overlay
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    width, height = size
    rgb, contacts = grasp_image(result, obj, client, size, yaw, pitch, distance, normal_length,
                                world_from_object)
    fig = Figure(figsize=(width / 100, height / 100), dpi=100)
    FigureCanvasAgg(fig)  # drawn on its own Agg canvas: pyplot's backend is left alone
    ax = fig.add_axes((0, 0, 1, 1))
    draw_grasp(ax, rgb, contacts)
    save_figure(fig, path, dpi=100)
    return rgb


def grasp_image(result, obj, client=None, size=(640, 480), yaw=None, pitch=None, distance=None,
                normal_length=0.02, world_from_object=None):
    """The picture of the last closure (see :func:`render_grasp` for the arguments) and its
    contacts in pixels.

    Returns
    -------
    rgb : (height, width, 3) uint8
    contacts : (n, 2, 2) float, pixels: per contact its point and the end of its normal
    """
    client = result.info.get('client') if client is None else client
    if client is None:
        from graspq_core.errors import InputError
        raise InputError('render_grasp needs the closure just made (its hand still in place)')
    width, height = size
    pose = np.eye(4) if world_from_object is None else np.asarray(world_from_object, float)
    view = _camera(result, obj, yaw, pitch, distance, pose)
    proj = pb.computeProjectionMatrixFOV(45, width / height, 0.01, 10.0)
    img = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER,
                            lightDirection=[1, 1, 2], shadow=0, physicsClientId=client)
    rgb = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]
    contacts = result.grasp.contacts if result.grasp is not None else []
    if not contacts:
        return rgb, np.zeros((0, 2, 2))
    points = np.array([c.point for c in contacts]) @ pose[:3, :3].T + pose[:3, 3]
    normals = np.array([c.normal for c in contacts]) @ pose[:3, :3].T
    a = project(points, view, proj, width, height)
    b = project(points - normal_length * normals, view, proj, width, height)
    return rgb, np.stack([a, b], axis=1)


def draw_grasp(ax, rgb, contacts):
    """Draw a grasp picture on matplotlib axes: contacts as red dots, normals green."""
    height, width = rgb.shape[:2]
    ax.imshow(rgb)
    ax.set_axis_off()
    for (x0, y0), (x1, y1) in contacts:
        ax.plot([x0, x1], [y0, y1], color=(0.1, 0.75, 0.1), linewidth=1.5)
    if len(contacts):
        ax.scatter(contacts[:, 0, 0], contacts[:, 0, 1], s=max(8, width / 40),
                   color=(0.95, 0.0, 0.0), zorder=3)
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
