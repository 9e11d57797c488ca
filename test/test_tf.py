"""Live /tf over real processes, read by a plain rclpy subscriber: the tracker's world <- object,
sim_driver's and the sim executor's robot frames (robot_state_publisher style), one tree rooted at
world whose hand pose is the arm's forward kinematics of the joint states."""

import os

import numpy as np
import pytest

from conftest import Client, Process, wait_for

rclpy = pytest.importorskip('rclpy')
from geometry_msgs.msg import PoseStamped  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402

pytestmark = pytest.mark.ros

NS = '/graspq'
ARM = [f'lbr_iiwa_joint_{i}' for i in range(1, 8)]
FINGER_TIPS = ('f1_dist', 'f2_dist', 'f3_dist')   # the Barrett's distal links
HAND_ROOT = 'palm'


def _exe(name):
    from graspq_core.cli.run import find_executable
    return find_executable('graspq_nodes', name)


def _matrix(t):
    from scipy.spatial.transform import Rotation
    m = np.eye(4)
    r, p = t.transform.rotation, t.transform.translation
    m[:3, :3] = Rotation.from_quat([r.x, r.y, r.z, r.w]).as_matrix()
    m[:3, 3] = [p.x, p.y, p.z]
    return m


def _stamp(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class TfListener:
    """/tf and /tf_static as a plain subscriber sees them: parent and transform per child."""

    def __init__(self, client):
        from graspq_nodes.tf_publishing import LATCHED_QOS, TF_QOS
        self.static, self.dynamic, self.by_stamp = {}, {}, {}
        client.node.create_subscription(TFMessage, '/tf_static', self._on_static, LATCHED_QOS)
        client.node.create_subscription(TFMessage, '/tf', self._on_tf, TF_QOS)

    def _on_static(self, msg):
        for t in msg.transforms:
            self.static[t.child_frame_id] = (t.header.frame_id, _matrix(t))

    def _on_tf(self, msg):
        for t in msg.transforms:
            self.dynamic[t.child_frame_id] = (t.header.frame_id, _matrix(t))
            self.by_stamp.setdefault(_stamp(t.header.stamp), {})[t.child_frame_id] = (
                t.header.frame_id, _matrix(t))

    def parents(self):
        """child -> parent; a child published by two parents is an error (REP 105: a tree)."""
        out = {}
        for source in (self.static, self.dynamic):
            for child, (parent, _) in source.items():
                assert out.get(child, parent) == parent, f'{child} has two parents'
                out[child] = parent
        return out

    def chain(self, frame, dynamic=None):
        """(frames from ``frame`` up to the root, (4, 4) root <- frame)."""
        dynamic = self.dynamic if dynamic is None else dynamic
        frames, matrix = [frame], np.eye(4)
        while frame in dynamic or frame in self.static:
            parent, m = dynamic[frame] if frame in dynamic else self.static[frame]
            matrix = m @ matrix
            frame = parent
            frames.append(frame)
            assert len(frames) < 100, 'tf has a cycle'
        return frames, matrix


def _kinematics():
    """graspq's own forward kinematics (pybullet) of the arm + Barrett the nodes simulate."""
    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.hands import load_hand
    from graspq_core.simulation.config import load_config
    from graspq_core.simulation.mount import combined_urdf
    cfg = load_config()
    urdf = combined_urdf(load_hand('barrett'), cfg.mount.flange, cfg.mount.adapter, cfg.mount.yaw)
    return ArmKinematics(urdf, cfg.arm), cfg


def test_sim_driver_and_tracker_frames(tmp_path, ros_env):
    driver = Process([_exe('sim_driver'), '--ros-args', '-r', f'__ns:={NS}'],
                     str(tmp_path / 'sim_driver.log'), env=dict(os.environ))
    tracker = Process([_exe('object_tracker'), '--ros-args', '-r', f'__ns:={NS}'],
                      str(tmp_path / 'tracker.log'), env=dict(os.environ))
    client = Client('tf_reader', single_threaded=True)
    try:
        tf = TfListener(client)
        states, truths, descriptions = {}, [], []
        node = client.node
        node.create_subscription(JointState, '/joint_states',
                                 lambda m: states.__setitem__(_stamp(m.header.stamp), m), 50)
        node.create_subscription(PoseStamped, f'{NS}/sim/object_pose_true', truths.append, 10)
        from graspq_nodes.tf_publishing import LATCHED_QOS
        node.create_subscription(String, '/robot_description', descriptions.append, LATCHED_QOS)
        arm = node.create_publisher(JointTrajectory, '/arm_controller/joint_trajectory', 10)
        assert wait_for(lambda: 'object' in tf.dynamic and 'f1_dist' in tf.dynamic
                        and HAND_ROOT in tf.static and truths, 60), \
            driver.output() + tracker.output()

        # one tree rooted at world: the object, the arm's links, the hand's links
        parents = tf.parents()
        assert parents['object'] == 'world'
        for tip in FINGER_TIPS:
            frames, _ = tf.chain(tip)
            assert frames[-1] == 'world' and HAND_ROOT in frames and 'lbr_iiwa_link_7' in frames \
                and 'lbr_iiwa_link_0' in frames, frames
        assert descriptions and 'file:///' in descriptions[-1].data

        # the tracked object is where the simulation has it, within the tracking noise
        _, world_object = tf.chain('object')
        truth = truths[-1].pose.position
        assert np.linalg.norm(world_object[:3, 3] - [truth.x, truth.y, truth.z]) < 0.02

        kin, cfg = _kinematics()

        def hand_matches_fk():
            """world <- palm from one /tf message equals the FK of the joint state of its stamp"""
            for stamp in sorted(set(tf.by_stamp) & set(states), reverse=True):
                frames = tf.by_stamp[stamp]
                if 'lbr_iiwa_link_7' not in frames:
                    continue
                msg = states[stamp]
                q = np.array([msg.position[list(msg.name).index(n)] for n in ARM])
                _, world_palm = tf.chain(HAND_ROOT, frames)
                return q, np.abs(world_palm - kin.fk(q)).max()
            return None

        q0, error = wait_for(hand_matches_fk, 10)
        assert error < 1e-6
        # the frames follow the arm: move joint 1 by 0.3 rad, tf moves with the joint states
        goal = np.array(cfg.arm.initial_joints, float)
        goal[0] += 0.3
        point = JointTrajectoryPoint(positions=[float(v) for v in goal])
        point.time_from_start.sec = 1
        arm.publish(JointTrajectory(joint_names=ARM, points=[point]))
        assert wait_for(lambda: (lambda r: r is not None and abs(r[0][0] - goal[0]) < 1e-3)(
            hand_matches_fk()), 20), driver.output()
        q1, error = hand_matches_fk()
        assert error < 1e-6 and abs(q1[0] - q0[0]) > 0.29
    finally:
        client.close()
        codes = driver.stop(), tracker.stop()
    assert codes == (0, 0), driver.output() + tracker.output()


def test_sim_executor_publishes_its_robot(tmp_path, ros_env):
    executor = Process([_exe('grasp_executor'), '--ros-args', '-r', f'__ns:={NS}', '-p',
                        f'bag_dir:={tmp_path / "bags"}'], str(tmp_path / 'executor.log'),
                       env=dict(os.environ))
    client = Client('tf_reader_executor', single_threaded=True)
    try:
        tf = TfListener(client)
        assert wait_for(lambda: 'f3_dist' in tf.dynamic and HAND_ROOT in tf.static, 60), \
            executor.output()
        frames, world_palm = tf.chain(HAND_ROOT)
        assert frames[-1] == 'world', frames
        kin, cfg = _kinematics()
        # idle, the simulated arm rests in its initial joints
        assert np.abs(world_palm - kin.fk(np.array(cfg.arm.initial_joints, float))).max() < 1e-6
    finally:
        client.close()
        code = executor.stop()
    assert code == 0, executor.output()
