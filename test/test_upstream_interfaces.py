"""tf2_msgs and control_msgs (upstream_interfaces/, or the distribution's): the RIHS01 type hashes
a real rclpy publisher announces equal upstream Jazzy's (values and sources in
upstream_interfaces/README.md)."""

import os

import pytest

from conftest import Client, ROOT, wait_for

rclpy = pytest.importorskip('rclpy')

pytestmark = pytest.mark.ros

#: RIHS01 hashes announced by ROS 2 Jazzy systems (upstream_interfaces/README.md says where)
JAZZY = {
    'tf2_msgs/msg/TFMessage':
        'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087',
    'control_msgs/msg/JointTrajectoryControllerState':
        'RIHS01_51d8dd89cc624cbe9daaeeb4d80d6de9b86168ffdc3be41fefc0953e3c26e480',
}


def _announced_hash(client, msg_type, topic):
    client.node.create_publisher(msg_type, topic, 1)
    infos = wait_for(lambda: client.node.get_publishers_info_by_topic(topic), 10)
    assert infos, f'no publisher seen on {topic}'
    return str(infos[0].topic_type_hash)


def test_type_hashes_equal_jazzy(ros_env):
    from control_msgs.msg import JointTrajectoryControllerState
    from tf2_msgs.msg import TFMessage
    client = Client('hash_check')
    try:
        got = {'tf2_msgs/msg/TFMessage': _announced_hash(client, TFMessage, 'hash_check/tf'),
               'control_msgs/msg/JointTrajectoryControllerState': _announced_hash(
                   client, JointTrajectoryControllerState, 'hash_check/state')}
    finally:
        client.close()
    assert got == JAZZY


def test_follow_joint_trajectory_hashes_equal_a_second_implementation(ros_env):
    """No published FollowJointTrajectory hash was found: its goal, result and feedback hashes,
    as rosidl generated them here, equal those of rosbags' own RIHS01 code over the same
    upstream definition."""
    import json

    from ament_index_python.packages import get_package_share_directory
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores
    share = get_package_share_directory('control_msgs')
    generated = {h['type_name']: h['hash_string'] for h in json.load(open(
        os.path.join(share, 'action', 'FollowJointTrajectory.json')))['type_hashes']}
    source = os.path.join(ROOT, 'upstream_interfaces', 'control_msgs')
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name in ('JointTolerance', 'JointComponentTolerance'):
        with open(os.path.join(source, 'msg', f'{name}.msg')) as f:
            types.update(get_types_from_msg(f.read(), f'control_msgs/msg/{name}'))
    with open(os.path.join(source, 'action', 'FollowJointTrajectory.action')) as f:
        parts = f.read().split('\n---\n')
    for part, text in zip(('Goal', 'Result', 'Feedback'), parts):
        # rosbags resolves a bare type name in its own package; the action's are control_msgs'
        for name in ('JointTolerance', 'JointComponentTolerance'):
            text = text.replace(f'\n{name}[]', f'\ncontrol_msgs/{name}[]')
        types.update(get_types_from_msg(text, f'control_msgs/action/FollowJointTrajectory_{part}'))
    store.register(types)
    for name in ['control_msgs/msg/JointTolerance'] + [
            f'control_msgs/action/FollowJointTrajectory_{part}'
            for part in ('Goal', 'Result', 'Feedback')]:
        assert generated[name] == store.hash_rihs01(name), name
