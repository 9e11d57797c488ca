"""Cross-checks against the ROS 2 build of graspq_msgs (skipped without rclpy / colcon install)."""

import json
from pathlib import Path
import sys

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'graspq_core' / 'tests' / 'bags'))
from bag_helpers import assert_records_equal
from graspq_core.bags import from_message, to_message, typestore
from graspq_core.bags.sample import sample_try

INSTALL_MSG = Path(__file__).resolve().parents[1] / 'install' / 'graspq_msgs' / 'share' / \
    'graspq_msgs' / 'msg'
TYPE = 'graspq_msgs/msg/ExperimentalGrasp'


@pytest.mark.skipif(not INSTALL_MSG.is_dir(), reason='graspq_msgs not built (colcon install/)')
def test_rihs01_hashes_match_rosidl():
    store = typestore()
    for path in sorted(INSTALL_MSG.glob('*.json')):
        name = f'graspq_msgs/msg/{path.stem}'
        hashes = {h['type_name']: h['hash_string'] for h in json.loads(path.read_text())
                  ['type_hashes']}
        assert hashes[name] == store.hash_rihs01(name), name


@pytest.mark.ros
def test_cdr_is_what_the_ros_typesupport_reads_and_writes():
    msg_module = pytest.importorskip('graspq_msgs.msg')
    serialization = pytest.importorskip('rclpy.serialization')
    store = typestore()
    record = sample_try(0)
    raw = bytes(store.serialize_cdr(to_message(record, store), TYPE))
    ros_msg = serialization.deserialize_message(raw, msg_module.ExperimentalGrasp)
    assert_records_equal(record, from_message(ros_msg))  # from_message also reads rclpy messages
    again = serialization.serialize_message(ros_msg)
    # rclpy's buffer has a few bytes more, and its alignment padding is not zeroed, so compare
    # what the bytes decode to rather than the bytes
    assert len(raw) <= len(again) <= len(raw) + 8
    back = serialization.deserialize_message(again, msg_module.ExperimentalGrasp)
    assert_records_equal(record, from_message(back))


@pytest.mark.ros
def test_bag_of_rclpy_serialized_messages_reads_back(tmp_path):
    """Bytes as rclpy serialises them (8 bytes longer than the CDR data) still read back."""
    msg_module = pytest.importorskip('graspq_msgs.msg')
    serialization = pytest.importorskip('rclpy.serialization')
    from rosbags.rosbag2 import StoragePlugin, Writer

    from graspq_core.bags import read_tries

    store = typestore()
    record = sample_try(1)
    ros_msg = serialization.deserialize_message(
        bytes(store.serialize_cdr(to_message(record, store), TYPE)), msg_module.ExperimentalGrasp)
    with Writer(tmp_path / 'b', version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection('/graspq/experiments', TYPE, typestore=store)
        writer.write(conn, 1, serialization.serialize_message(ros_msg))
    (back,) = read_tries(tmp_path / 'b')
    assert_records_equal(record, back)
