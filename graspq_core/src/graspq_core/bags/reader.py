"""Reading graspq bags back with ``rosbags.highlevel.AnyReader``.

AnyReader registers the message definitions stored in the bag, so no generated code (and no copy
of the ``.msg`` files) is needed to read a bag, including ``graspq_msgs`` types.
"""

from pathlib import Path
from typing import Any

from graspq_core.bags.convert import EXPERIMENTAL_GRASP, from_message
from graspq_core.bags.metadata import read_metadata
from graspq_core.errors import InputError
from graspq_core.files import check_input_file

EXPERIMENTS_TOPIC = '/graspq/experiments'


def _reader(bag_path):
    from rosbags.highlevel import AnyReader, AnyReaderError
    from rosbags.rosbag2 import ReaderError

    path = Path(bag_path)
    if not path.exists():
        raise InputError(f'{bag_path}: no such bag')
    if path.is_dir():
        md = read_metadata(path)  # one-line errors for a folder that is no bag (or a broken one)
        for name in md.get('relative_file_paths', []):
            check_input_file(path / name, 'bag file')
    else:
        check_input_file(path, 'bag file')
    reader = AnyReader([path])
    try:
        reader.open()
    except (AnyReaderError, ReaderError, OSError, UnicodeDecodeError, ValueError, KeyError,
            TypeError) as exc:
        reason = str(exc).splitlines()[0][:160] if str(exc) else type(exc).__name__
        raise InputError(f'{bag_path}: not a readable bag ({reason})') from None
    return reader


def _is_empty(path):
    # a bag closed before its first try lists no file; AnyReader refuses it (no definitions)
    from graspq_core.bags.metadata import read_metadata

    path = Path(path)
    if not (path.is_dir() and (path / 'metadata.yaml').is_file()):
        return False
    md = read_metadata(path)
    return md.get('relative_file_paths') == [] and 'topics_with_message_count' in md


def _deserialize(reader, raw, msgtype):
    from rosbags.highlevel import AnyReaderError
    from rosbags.serde import SerdeError

    try:
        return reader.deserialize(raw, msgtype)
    except (SerdeError, AnyReaderError):
        # rclpy.serialization.serialize_message (Jazzy, Fast-CDR 2) returns buffers 8 bytes longer
        # than the CDR data (not even zeroed), which rosbags' size check (3 bytes of padding at
        # most) rejects; decode the message and ignore such a short tail
        raw = bytes(raw)
        if len(raw) < 4 or raw[:2] not in (b'\x00\x00', b'\x00\x01'):
            raise
        msgdef = reader.typestore.get_msgdef(msgtype)
        func = msgdef.deserialize_cdr_le if raw[1] else msgdef.deserialize_cdr_be
        message, pos = func(raw[4:], 0, msgdef.cls, reader.typestore)
        if len(raw) - 4 - pos > 8:
            raise
        return message


def read_messages(bag_path, topics=None):
    """Iterate over the messages of a bag in time order.

    Parameters
    ----------
    bag_path : str or Path, a bag folder (or a single ``.mcap`` file)
    topics : iterable of str or None, only these topics (default: all)

    Yields
    ------
    (topic, msgtype, timestamp_ns, message) : message is the deserialised rosbags object
    """
    for reader, conn, t_ns, raw in _raw_messages(bag_path, topics):
        yield conn.topic, conn.msgtype, t_ns, _deserialize(reader, raw, conn.msgtype)


def read_tries(bag_path, topic=EXPERIMENTS_TOPIC):
    """Every try in a bag.

    Returns
    -------
    tries : list of types.ExperimentalGrasp, in bag time order
    """
    return [from_message(msg) for _, msgtype, _, msg in read_messages(bag_path, [topic])
            if msgtype == EXPERIMENTAL_GRASP]


def bag_info(bag_path):
    """A summary like ``ros2 bag info``.

    Returns
    -------
    info : dict with ``path``, ``version``, ``storage_identifier``, ``ros_distro``, ``files``
      (names), ``size_bytes``, ``start_ns``, ``end_ns``, ``duration_s``, ``message_count``,
      ``tries`` and ``topics`` (name -> {``type``, ``count``, ``serialization_format``,
      ``durability``, ``type_description_hash``})
    """
    from graspq_core.bags.metadata import read_metadata

    path = Path(bag_path)
    if _is_empty(path):
        md = read_metadata(path)
        try:
            topics = {t['topic_metadata']['name']: {
                'type': t['topic_metadata']['type'], 'count': 0, 'serialization_format': 'cdr',
                'durability': '',
                'type_description_hash': t['topic_metadata']['type_description_hash']}
                for t in md.get('topics_with_message_count') or []}
        except (KeyError, TypeError):
            raise InputError(f'{bag_path}: metadata.yaml has malformed topic entries') from None
        return {'path': str(path), 'version': md.get('version'), 'storage_identifier': 'mcap',
                'ros_distro': md.get('ros_distro'), 'files': [], 'size_bytes': 0, 'start_ns': 0,
                'end_ns': 0, 'duration_s': 0.0, 'message_count': 0, 'tries': 0,
                'topics': topics}
    reader = _reader(path)
    try:
        topics = {}
        for c in reader.connections:
            entry = topics.setdefault(c.topic, {'type': c.msgtype, 'count': 0,
                                                'serialization_format': 'cdr',
                                                'durability': '', 'type_description_hash': ''})
            entry['count'] += int(c.msgcount)
            qos = getattr(c.ext, 'offered_qos_profiles', None) or []
            if qos:
                entry['durability'] = qos[0].durability.name.lower()
            entry['type_description_hash'] = c.digest or entry['type_description_hash']
        count = int(reader.message_count)
        start, end = (int(reader.start_time), int(reader.end_time)) if count else (0, 0)
    finally:
        reader.close()
    info: dict[str, Any] = {
        'path': str(path), 'version': None, 'storage_identifier': 'mcap', 'ros_distro': None,
        'files': [path.name], 'size_bytes': path.stat().st_size if path.is_file() else 0}
    if path.is_dir():
        md = read_metadata(path)
        info.update(version=md.get('version'), storage_identifier=md.get('storage_identifier'),
                    ros_distro=md.get('ros_distro'), files=list(md.get('relative_file_paths', [])))
        info['size_bytes'] = sum((path / f).stat().st_size for f in info['files'])
    # rosbags reports end as last + 1 ns
    info.update(start_ns=start, end_ns=max(end - 1, start),
                duration_s=max(end - 1 - start, 0) / 1e9 if count else 0.0,
                message_count=count,
                tries=topics.get(EXPERIMENTS_TOPIC, {}).get('count', 0), topics=topics)
    return info


def read_raw(bag_path, topics=None):
    """Iterate over the serialised messages of a bag in time order (for republishing).

    Yields
    ------
    (topic, msgtype, timestamp_ns, raw, durability) : raw is the CDR buffer (with its 4-byte
      encapsulation header, the rmw serialised form); durability 'transient_local' or 'volatile'
      from the recorded QoS
    """
    for _, conn, t_ns, raw in _raw_messages(bag_path, topics):
        yield conn.topic, conn.msgtype, t_ns, bytes(raw), _durability(conn)


def _raw_messages(bag_path, topics=None):
    """(reader, connection, timestamp_ns, raw) of a bag's messages in time order."""
    if _is_empty(bag_path):
        return
    reader = _reader(bag_path)
    try:
        wanted = None if topics is None else set(topics)
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not conns:
            return
        for conn, t_ns, raw in reader.messages(connections=conns):
            yield reader, conn, t_ns, raw
    finally:
        reader.close()


def _durability(conn):
    profiles = getattr(conn.ext, 'offered_qos_profiles', None) or []
    for profile in profiles:
        if 'TRANSIENT_LOCAL' in str(getattr(profile, 'durability', '')).upper():
            return 'transient_local'
    return 'volatile'
