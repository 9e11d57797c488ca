import re

import numpy as np
import pytest
import yaml

from bag_helpers import assert_records_equal
from graspq_core.bags import BagWriter, read_messages, read_tries
from graspq_core.bags.sample import sample_stream, sample_try, write_sample_bag
from graspq_core.errors import InputError

QOS_KEYS = {'history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
            'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions'}


def test_round_trip_every_field(sample_bag):
    path, records = sample_bag
    back = read_tries(path)
    assert [r.try_id for r in back] == [r.try_id for r in records]
    for a, b in zip(records, back):
        assert_records_equal(a, b)
    assert any(np.isnan(v) for v in back[0].metrics.values())
    assert back[0].contacts and isinstance(back[0].contacts[0].joints[0], int)


def test_metadata_has_the_fields_and_types_jazzy_reads(sample_bag):
    path, records = sample_bag
    doc = yaml.safe_load((path / 'metadata.yaml').read_text())
    info = doc['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert isinstance(info['ros_distro'], str) and info['ros_distro']
    assert info['compression_format'] == '' and info['compression_mode'] == ''
    assert isinstance(info['duration']['nanoseconds'], int)
    assert info['starting_time']['nanoseconds_since_epoch'] == 0  # sim time starts at 0
    assert info['duration']['nanoseconds'] == int(records[-1].stamp * 1e9)
    assert 'custom_data' in info and info['custom_data']['graspq_tries'] == str(len(records))
    files = info['files']
    assert [f['path'] for f in files] == info['relative_file_paths']
    assert all((path / f['path']).is_file() and f['path'].endswith('.mcap') for f in files)
    assert sorted(p.name for p in path.glob('*.mcap')) == sorted(info['relative_file_paths'])
    assert len(files) == 3  # 5 tries merged every 2: 2 + 2 + 1
    for f in files:
        assert isinstance(f['starting_time']['nanoseconds_since_epoch'], int)
        assert isinstance(f['duration']['nanoseconds'], int) and isinstance(f['message_count'], int)
    assert sum(f['message_count'] for f in files) == info['message_count']
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert sum(t['message_count'] for t in topics.values()) == info['message_count']
    assert topics['/graspq/experiments']['message_count'] == len(records)
    assert topics['/graspq/experiments']['topic_metadata']['type'] == \
        'graspq_msgs/msg/ExperimentalGrasp'
    for t in topics.values():
        tm = t['topic_metadata']
        assert tm['serialization_format'] == 'cdr'
        assert re.fullmatch(r'RIHS01_[0-9a-f]{64}', tm['type_description_hash'])
        assert re.fullmatch(r'[a-z0-9_]+/msg/[A-Za-z0-9]+', tm['type'])
        profiles = tm['offered_qos_profiles']
        assert isinstance(profiles, list) and len(profiles) == 1  # v9: a list, not a string
        assert set(profiles[0]) == QOS_KEYS
        assert profiles[0]['reliability'] in ('reliable', 'best_effort')
        assert isinstance(profiles[0]['deadline']['sec'], int)
    assert topics['/tf_static']['topic_metadata']['offered_qos_profiles'][0]['durability'] == \
        'transient_local'
    assert topics['/tf_static']['message_count'] == len(files)


def test_foxglove_reader_decodes_the_embedded_schema(sample_bag):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    path, records = sample_bag
    first = min(path.glob('*.mcap'), key=lambda p: p.stat().st_mtime)
    seen = {}
    with open(first, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, _, decoded in reader.iter_decoded_messages():
            seen.setdefault(channel.topic, (schema, decoded))
            assert channel.message_encoding == 'cdr'
            assert 'offered_qos_profiles' in channel.metadata
    schema, exp = seen['/graspq/experiments']
    assert schema.encoding == 'ros2msg' and 'MSG: graspq_msgs/Contact' in schema.data.decode()
    assert exp.try_id == records[0].try_id
    assert exp.contacts[0].joints[0] in records[0].joint_names
    assert exp.metrics.qa1 == records[0].metrics['QA1']
    assert set(seen) >= {'/graspq/grasp_markers', '/tf', '/tf_static', '/joint_states',
                         '/graspq/object_pose'}


def test_markers_find_both_frames_in_tf_at_their_stamp(sample_bag):
    path, records = sample_bag
    tf = {}
    markers = []
    for topic, _, t_ns, msg in read_messages(path, ['/tf', '/graspq/grasp_markers']):
        if topic == '/tf':
            for tr in msg.transforms:
                stamp = (tr.header.stamp.sec, tr.header.stamp.nanosec)
                tf.setdefault(stamp, set()).add((tr.header.frame_id, tr.child_frame_id))
        else:
            markers.append((t_ns, msg))
    assert len(markers) == len(records)
    for t_ns, msg in markers:
        frames = {m.header.frame_id for m in msg.markers}
        stamp = (msg.markers[1].header.stamp.sec, msg.markers[1].header.stamp.nanosec)
        assert stamp[0] * 10**9 + stamp[1] == t_ns
        assert msg.markers[0].action == 3  # DELETEALL first
        assert {('world', 'object'), ('world', 'hand')} <= tf[stamp]
        assert frames <= {'world', 'object'}


def test_streams_are_written_with_their_times(tmp_path):
    record = sample_try(2)
    stream = sample_stream(record, rate=4.0)
    with BagWriter(tmp_path / 'b') as writer:
        writer.write_try(record, stream)
    poses = [(t, m) for _, _, t, m in read_messages(tmp_path / 'b', ['/graspq/object_pose'])]
    assert len(poses) == len(stream.tracked_poses)
    t0, p0 = stream.tracked_poses[0]
    assert poses[0][0] == round(t0 * 1e9)
    assert poses[0][1].pose.position.x == p0.position[0]
    joints = list(read_messages(tmp_path / 'b', ['/joint_states']))
    np.testing.assert_array_equal(joints[-1][3].position, stream.joint_states[-1][2])


def test_append_continues_a_bag_and_drops_orphans(tmp_path):
    path = tmp_path / 'b'
    records = write_sample_bag(path, n_tries=3, tries_per_file=2, streams=False)
    (path / 'b_99.mcap').write_bytes(b'half a file')  # as left by a crash before the commit
    with pytest.raises(InputError, match='exists'):
        BagWriter(path).open()
    more = [sample_try(i) for i in range(3, 5)]
    with BagWriter(path, append=True, tries_per_file=2) as writer:
        for r in more:
            writer.write_try(r)
    assert not (path / 'b_99.mcap').exists()
    back = read_tries(path)
    assert [r.try_id for r in back] == [r.try_id for r in records + more]
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['custom_data']['graspq_tries'] == '5'
    assert not (path / '.incoming').exists()


def test_writer_rejects_bad_settings(tmp_path):
    with pytest.raises(InputError):
        BagWriter(tmp_path / 'b', tries_per_file=0).open()


def test_bad_input_writes_nothing(tmp_path):
    record = sample_try(0)
    with BagWriter(tmp_path / 'b') as writer:
        with pytest.raises(InputError, match='stream field'):
            writer.write_try(record, {'poses': []})
        record.score = 'MAYBE'
        with pytest.raises(InputError, match='score'):
            writer.write_try(record)
    assert read_tries(tmp_path / 'b') == []
    assert not list((tmp_path / 'b').glob('*.mcap'))


def test_custom_data_says_which_backend_executed_the_tries(tmp_path):
    with BagWriter(tmp_path / 'b', custom_data={'graspq_backend': 'ros'}) as writer:
        writer.write_try(sample_try(0))
    info = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    custom = info['rosbag2_bagfile_information']['custom_data']
    assert custom == {'graspq_backend': 'ros', 'graspq_tries': '1'}


def test_a_failed_write_keeps_the_recorded_tries_and_leaves_no_incoming_folder(tmp_path,
                                                                              monkeypatch):
    import errno

    from rosbags.rosbag2.storage_mcap import McapWriter
    path = tmp_path / 'bag'
    writer = BagWriter(path, tries_per_file=10).open()
    first = sample_try(0)
    writer.write_try(first)

    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, 'No space left on device')
    monkeypatch.setattr(McapWriter, 'write', full_disk)
    with pytest.raises(OSError) as caught:
        writer.write_try(sample_try(1))
    assert caught.value.filename == str(path) and caught.value.errno == errno.ENOSPC
    assert not (path / '.incoming').exists()
    monkeypatch.undo()
    writer.close()
    assert [r.try_id for r in read_tries(path)] == [first.try_id]
