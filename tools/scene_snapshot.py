"""A headless picture of what RViz / Foxglove would show of a running graspq suite.

RViz is not installable on this machine (no rviz2 wheel), so this draws, with matplotlib, the same
topics the shipped RViz config and Foxglove layout display, placed through the same transforms a
tf2 listener would use: the robot's links (a line per URDF joint, from /tf and /tf_static), the
frames world, object and the hand's root, the object's mesh and the ranked grasps from
/graspq/ranked_grasps/markers (in whatever frame they are stamped, looked up on tf). It checks
the data those views need; it is not a picture of RViz itself.

    source env.sh; graspq up &
    python tools/scene_snapshot.py --rank bottle,barrett --out docs/img/scene_tf_markers.png
"""

import argparse
import sys
import threading
import time

import numpy as np


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--out', required=True, help='PNG to write')
    p.add_argument('--namespace', default='/graspq')
    p.add_argument('--rank', metavar='OBJECT,HAND', help='call rank_grasps first (at the tracked '
                   'pose), so there are markers to draw')
    p.add_argument('--timeout', type=float, default=90.0, help='s to wait for the topics')
    return p.parse_args()


def matrix_of(transform):
    from scipy.spatial.transform import Rotation
    m = np.eye(4)
    r, t = transform.rotation, transform.translation
    m[:3, :3] = Rotation.from_quat([r.x, r.y, r.z, r.w]).as_matrix()
    m[:3, 3] = [t.x, t.y, t.z]
    return m


def pose_matrix(pose):
    from scipy.spatial.transform import Rotation
    m = np.eye(4)
    q = pose.orientation
    m[:3, :3] = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()
    m[:3, 3] = [pose.position.x, pose.position.y, pose.position.z]
    return m


class Scene:
    def __init__(self, node, namespace):
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray

        from graspq_nodes.tf_publishing import LATCHED_QOS, TF_QOS
        self.parent = {}   # child -> (parent, (4, 4) parent <- child)
        self.markers = None
        self.lock = threading.Lock()
        node.create_subscription(TFMessage, '/tf', self._on_tf, TF_QOS)
        node.create_subscription(TFMessage, '/tf_static', self._on_tf, LATCHED_QOS)
        node.create_subscription(MarkerArray, f'{namespace}/ranked_grasps/markers',
                                 self._on_markers, 10)

    def _on_tf(self, msg):
        with self.lock:
            for t in msg.transforms:
                self.parent[t.child_frame_id] = (t.header.frame_id, matrix_of(t.transform))

    def _on_markers(self, msg):
        self.markers = msg

    def world_from(self, frame):
        """(4, 4) world <- frame through tf, or None when the chain does not reach world."""
        with self.lock:
            m = np.eye(4)
            for _ in range(100):
                if frame == 'world':
                    return m
                if frame not in self.parent:
                    return None
                frame, step = self.parent[frame]
                m = step @ m
        return None


def draw(scene, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from visualization_msgs.msg import Marker
    fig = Figure(figsize=(9, 7), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection='3d')
    # the robot: a segment per joint, parent link origin -> child link origin
    for child, (parent, _) in list(scene.parent.items()):
        a, b = scene.world_from(parent), scene.world_from(child)
        if a is not None and b is not None and child != 'object':
            ax.plot(*np.c_[a[:3, 3], b[:3, 3]], color='0.35', linewidth=2.5)
    for frame in ('world', 'object', 'palm'):
        m = scene.world_from(frame)
        if m is None:
            continue
        for axis, colour in zip(m[:3, :3].T, ('r', 'g', 'b')):
            ax.plot(*np.c_[m[:3, 3], m[:3, 3] + 0.08 * axis], color=colour, linewidth=2)
        ax.text(*(m[:3, 3] + [0, 0, 0.02]), frame, fontsize=8)
    for marker in scene.markers.markers if scene.markers else []:
        if marker.action != Marker.ADD:
            continue
        m = scene.world_from(marker.header.frame_id)
        if m is None:
            continue
        m = m @ pose_matrix(marker.pose)
        points = np.array([[p.x, p.y, p.z] for p in marker.points]).reshape(-1, 3)
        points = points @ m[:3, :3].T + m[:3, 3] if len(points) else points
        colour = (marker.color.r, marker.color.g, marker.color.b)
        if marker.type == Marker.TRIANGLE_LIST and len(points):
            triangles = points.reshape(-1, 3, 3)[::max(len(points) // 3 // 1500, 1)]
            ax.add_collection3d(Poly3DCollection(triangles, facecolor=(0.85, 0.65, 0.3, 0.55),
                                                 edgecolor='none'))
        elif marker.type == Marker.ARROW and len(points) == 2:
            ax.plot(*points.T, color=colour, linewidth=2)
        elif marker.type == Marker.CUBE:
            ax.scatter(*m[:3, 3], color=colour, s=30, marker='s')
        elif marker.type == Marker.TEXT_VIEW_FACING:
            ax.text(*m[:3, 3], marker.text, fontsize=7)
    ax.set_xlim(-0.05, 0.85)
    ax.set_ylim(-0.45, 0.45)
    ax.set_zlim(0.0, 0.9)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=-150)
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    ax.set_zlabel('z (m)')
    ax.set_title('/tf (robot links, world, object, palm) and /graspq/ranked_grasps/markers, '
                 'placed through tf', fontsize=9)
    fig.savefig(path)


def main():
    args = parse_args()
    import rclpy
    from rclpy.executors import MultiThreadedExecutor
    rclpy.init()
    node = rclpy.create_node('scene_snapshot')
    scene = Scene(node, args.namespace)
    executor = MultiThreadedExecutor()
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    try:
        end = time.monotonic() + args.timeout
        while time.monotonic() < end and (scene.world_from('object') is None
                                          or scene.world_from('palm') is None):
            time.sleep(0.2)
        if scene.world_from('object') is None or scene.world_from('palm') is None:
            print('scene_snapshot: no tf chain world -> object and world -> palm',
                  file=sys.stderr)
            return 1
        if args.rank:
            from graspq_msgs.srv import RankGrasps
            object_id, hand = args.rank.split(',')
            client = node.create_client(RankGrasps, f'{args.namespace}/rank_grasps')
            if not client.wait_for_service(timeout_sec=args.timeout):
                print('scene_snapshot: rank_grasps not available', file=sys.stderr)
                return 1
            future = client.call_async(RankGrasps.Request(object_id=object_id, hand=hand,
                                                          max_grasps=5, max_candidates=120,
                                                          seed=7))
            while not future.done() and time.monotonic() < end + 600:
                time.sleep(0.1)
            print(f'scene_snapshot: {future.result().message}')
        while scene.markers is None and time.monotonic() < end + 600:
            time.sleep(0.2)
        time.sleep(1.0)   # the latest transforms
        draw(scene, args.out)
        print(f'scene_snapshot: {args.out}')
        return 0
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
