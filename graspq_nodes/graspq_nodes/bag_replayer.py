"""bag_replayer: plays a recorded bag back onto its topics with its timing (the stand-in for
``ros2 bag play`` on machines without rosbag2), so that live nodes can relabel recorded tries.

Messages are republished as recorded (serialised CDR, no conversion); a topic whose type has no
Python message package here (e.g. tf2_msgs from the pip wheels) is skipped with a warning.
The recorded durability is re-offered (transient_local for /tf_static).
"""

import importlib
import time

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from graspq_core.bags import bag_info, read_raw
from graspq_core.errors import GraspqError, InputError
from graspq_nodes.guard import GuardedNode
from graspq_nodes.spin import declare, run


def message_class(msgtype):
    """'pkg/msg/Type' -> the rclpy message class, or None when it is not installed."""
    package, _, name = msgtype.split('/')
    try:
        return getattr(importlib.import_module(f'{package}.msg'), name)
    except (ImportError, AttributeError):
        return None


class BagReplayer(GuardedNode):

    def __init__(self):
        super().__init__('bag_replayer')
        ro = {'read_only': True}
        self._bag = declare(self, 'bag', '', 'bag folder (or .mcap file) to play', **ro)
        self._rate = declare(self, 'rate', 1.0, 'playback speed factor (> 0; 1 = recorded timing)',
                             **ro)
        self._topics = declare(self, 'topics', [''], "topics to play ([''] = all; recorded names "
                               'are absolute: remap them with -r to play into another namespace)',
                               **ro)
        self._delay = declare(self, 'start_delay', 1.0, 's to wait before playing', **ro)
        self._wait_subs = declare(self, 'wait_for_subscribers', 10.0,
                                  'up to this many s more until every played topic has a '
                                  'subscriber (0 = do not wait)', **ro)
        self._exit = declare(self, 'exit_when_done', True, 'shut down after the last message',
                             **ro)
        if not self._bag:
            raise InputError('parameter bag is required')
        if not 0 < self._rate <= 1000:
            raise InputError(f'rate must be in (0, 1000], got {self._rate}')
        if not (0 <= self._delay <= 600 and 0 <= self._wait_subs <= 600):
            raise InputError('start_delay and wait_for_subscribers must be in [0, 600] s')
        self._topic_publishers = {}
        self.played = 0
        self.skipped = set()
        wanted = [t for t in self._topics if t]
        # Publishers first, playback after start_delay: subscribers must discover them before
        # the first message, or (volatile QoS) they miss it.
        for topic, meta in bag_info(self._bag)['topics'].items():
            if not wanted or topic in wanted:
                self._publisher(topic, meta['type'],
                                'transient_local' if 'transient' in str(meta.get('durability'))
                                else 'volatile')
        self._created = time.monotonic()
        self._timer = self.guarded_timer(0.1, self._maybe_play)
        self._started = False

    def _maybe_play(self):
        waited = time.monotonic() - self._created
        if waited < self._delay:
            return
        pubs = [pub for _, pub in self._topic_publishers.values() if pub is not None]
        ready = all(pub.get_subscription_count() > 0 for pub in pubs)
        if ready or waited >= self._delay + self._wait_subs:
            self._timer.cancel()
            self._play_once()

    def _publisher(self, topic, msgtype, durability):
        if topic not in self._topic_publishers:
            cls = message_class(msgtype)
            qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL
                             if durability == 'transient_local' else DurabilityPolicy.VOLATILE)
            self._topic_publishers[topic] = (
                cls, self.create_publisher(cls, topic, qos) if cls else None)
            if cls is None:
                self.skipped.add(f'{topic} ({msgtype})')
                self.get_logger().warning(f'skipping {topic}: no Python type for {msgtype}')
        return self._topic_publishers[topic]

    def _play_once(self):
        if self._started:
            return
        self._started = True
        topics = [t for t in self._topics if t] or None
        t0_bag, t0_wall = None, time.monotonic()
        try:
            for topic, msgtype, t_ns, raw, durability in read_raw(self._bag, topics):
                if self.stopping.is_set():
                    break
                cls, pub = self._publisher(topic, msgtype, durability)
                if pub is None:
                    continue
                if t0_bag is None:
                    t0_bag = t_ns
                delay = (t_ns - t0_bag) * 1e-9 / self._rate - (time.monotonic() - t0_wall)
                if delay > 0:
                    self.stopping.wait(delay)
                pub.publish(deserialize_message(raw, cls))
                self.played += 1
        except GraspqError as exc:
            self.get_logger().error(str(exc))
        except Exception as exc:  # noqa: BLE001 - a broken bag ends the playback, not the node
            self.get_logger().error(f'playback stopped: {type(exc).__name__}: {exc}'[:300])
        self.get_logger().info(f'played {self.played} messages from {self._bag}'
                               + (f'; skipped {", ".join(sorted(self.skipped))}'
                                  if self.skipped else ''))
        if self._exit and not self.stopping.is_set():
            time.sleep(0.5)  # let the last messages leave before shutting down
            self.context.try_shutdown()  # spin ends with ExternalShutdownException: clean exit


def main(args=None):
    return run(BagReplayer, args)


if __name__ == '__main__':
    main()
