"""rosbag2 (Jazzy, MCAP) bags of experimental grasps, written and read with ``rosbags``.

Writing registers the ``graspq_msgs`` types from their ``.msg`` files; reading uses the definitions
stored in the bag (no generated code). Layout, topics and crash safety: docs/bags.md.
"""

from graspq_core.bags.convert import from_message, to_dict, to_message
from graspq_core.bags.reader import bag_info, read_messages, read_raw, read_tries
from graspq_core.bags.msgtypes import make_message, msg_dir, read_msg_definitions, typestore
from graspq_core.bags.writer import TOPIC_NAMES, TOPICS, BagWriter, TryStream

__all__ = ['BagWriter', 'TryStream', 'TOPICS', 'TOPIC_NAMES', 'read_tries', 'read_messages',
           'read_raw', 'bag_info', 'to_dict', 'to_message', 'from_message', 'typestore',
           'make_message', 'msg_dir', 'read_msg_definitions']
