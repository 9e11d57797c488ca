import pytest

from graspq_core.bags import bag_info, read_messages, read_tries
from graspq_core.errors import InputError


def test_bag_info_counts_like_ros2_bag_info(sample_bag):
    path, records = sample_bag
    info = bag_info(path)
    assert info['tries'] == len(records) and info['version'] == 9
    assert info['topics']['/graspq/experiments']['type'] == 'graspq_msgs/msg/ExperimentalGrasp'
    assert info['message_count'] == sum(t['count'] for t in info['topics'].values())
    assert info['duration_s'] == pytest.approx(records[-1].stamp)
    assert info['topics']['/tf_static']['durability'] == 'transient_local'
    assert info['size_bytes'] > 0 and len(info['files']) == 3


def test_read_messages_filters_topics_and_keeps_time_order(sample_bag):
    path, records = sample_bag
    got = list(read_messages(path, ['/graspq/experiments']))
    assert [topic for topic, _, _, _ in got] == ['/graspq/experiments'] * len(records)
    times = [t for _, _, t, _ in got]
    assert times == sorted(times) and times[0] == int(records[0].stamp * 1e9)
    assert list(read_messages(path, ['/nothing'])) == []


def test_single_mcap_file_reads_too(sample_bag):
    path, records = sample_bag
    first = sorted(path.glob('*.mcap'), key=lambda p: p.stat().st_mtime)[0]
    assert [r.try_id for r in read_tries(first)] == [r.try_id for r in records[:2]]


def test_missing_or_broken_bags_raise_input_error(tmp_path):
    with pytest.raises(InputError, match='no such bag'):
        read_tries(tmp_path / 'none')
    (tmp_path / 'bad').mkdir()
    (tmp_path / 'bad' / 'metadata.yaml').write_text('rosbag2_bagfile_information: {}\n')
    with pytest.raises(InputError):
        bag_info(tmp_path / 'bad')


def test_bag_closed_before_any_try_reads_as_empty(tmp_path):
    from graspq_core.bags import BagWriter

    with BagWriter(tmp_path / 'e'):
        pass
    assert read_tries(tmp_path / 'e') == []
    info = bag_info(tmp_path / 'e')
    assert info['tries'] == 0 and info['topics']['/graspq/experiments']['count'] == 0
