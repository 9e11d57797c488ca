"""``metadata.yaml`` of a rosbag2 Jazzy bag: topics, QoS profiles, composition and atomic writes.

The writer composes the metadata itself (rather than letting each ``rosbags`` writer write one)
because a graspq bag is several MCAP files listed in one ``metadata.yaml``; see docs/bags.md.
"""

import os
from pathlib import Path

import yaml

from graspq_core.errors import InputError
from graspq_core.files import atomic_write

VERSION = 9
#: Largest metadata.yaml read; a bag of 10,000 tries has one of about 10 kB.
MAX_METADATA_BYTES = 16 * 2 ** 20
ROS_DISTRO = 'jazzy'
# rmw's "infinite" duration as rosbag2 records it
_INFINITE = {'sec': 9223372036, 'nsec': 854775807}


def qos_profile(depth=10, durability='volatile', reliability='reliable'):
    """One offered QoS profile in the rosbag2 v9 form (string enums)."""
    return {'history': 'keep_last', 'depth': int(depth), 'reliability': reliability,
            'durability': durability, 'deadline': dict(_INFINITE), 'lifespan': dict(_INFINITE),
            'liveliness': 'automatic', 'liveliness_lease_duration': dict(_INFINITE),
            'avoid_ros_namespace_conventions': False}


def rosbags_qos(profile):
    """The ``rosbags.interfaces.Qos`` of a :func:`qos_profile` dict."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    def t(d):
        return QosTime(d['sec'], d['nsec'])

    return Qos(QosHistory[profile['history'].upper()], profile['depth'],
               QosReliability[profile['reliability'].upper()],
               QosDurability[profile['durability'].upper()], t(profile['deadline']),
               t(profile['lifespan']), QosLiveliness[profile['liveliness'].upper()],
               t(profile['liveliness_lease_duration']), profile['avoid_ros_namespace_conventions'])


def compose(files, topics, topic_counts, custom_data=None):
    """The ``metadata.yaml`` document of a bag.

    Parameters
    ----------
    files : list of dict with ``path`` (file name), ``start`` (ns), ``duration`` (ns), ``count``
    topics : list of dict with ``name``, ``type``, ``qos`` (profile dict), ``hash`` (RIHS01)
    topic_counts : dict topic name -> message count
    custom_data : dict str -> str or None

    Returns
    -------
    document : dict with the single key ``rosbag2_bagfile_information``
    """
    starts = [f['start'] for f in files if f['count']]
    ends = [f['start'] + f['duration'] for f in files if f['count']]
    start = min(starts) if starts else 0
    return {'rosbag2_bagfile_information': {
        'version': VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': (max(ends) - start) if ends else 0},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': sum(f['count'] for f in files),
        'topics_with_message_count': [
            {'topic_metadata': {'name': t['name'], 'type': t['type'],
                                'serialization_format': 'cdr',
                                'offered_qos_profiles': [t['qos']],
                                'type_description_hash': t['hash']},
             'message_count': int(topic_counts.get(t['name'], 0))}
            for t in topics],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [f['path'] for f in files],
        'files': [{'path': f['path'], 'starting_time': {'nanoseconds_since_epoch': f['start']},
                   'duration': {'nanoseconds': f['duration']}, 'message_count': f['count']}
                  for f in files],
        'custom_data': dict(custom_data) if custom_data else None,
        'ros_distro': ROS_DISTRO,
    }}


def dump_yaml(document):
    """YAML text of a document (libyaml's dumper when available: metadata is rewritten per try)."""
    dumper = getattr(yaml, 'CSafeDumper', yaml.SafeDumper)
    return yaml.dump(document, Dumper=dumper, sort_keys=False, default_flow_style=False)


def write_metadata(bag_dir, document):
    """Write ``metadata.yaml`` atomically (temporary file, fsync, rename)."""
    path = Path(bag_dir) / 'metadata.yaml'
    # the rename is the commit point: a reader sees the old or the new file list, never half
    with atomic_write(path, 'w', encoding='utf-8') as f:
        f.write(dump_yaml(document))
        f.flush()
        os.fsync(f.fileno())


def read_metadata(bag_dir):
    """The ``rosbag2_bagfile_information`` dict of a bag folder."""
    path = Path(bag_dir) / 'metadata.yaml'
    if not path.is_file():
        raise InputError(f'{bag_dir}: not a rosbag2 bag (no metadata.yaml)')
    try:
        if path.stat().st_size > MAX_METADATA_BYTES:
            raise InputError(f'{path}: larger than {MAX_METADATA_BYTES // 2 ** 20} MiB, not a '
                             'rosbag2 metadata file')
        with open(path, encoding='utf-8') as f:
            info = yaml.safe_load(f)['rosbag2_bagfile_information']
    except UnicodeDecodeError:
        raise InputError(f'{path}: not UTF-8 text, not a rosbag2 metadata file') from None
    except OSError as exc:
        raise InputError(f'{path}: cannot read ({exc.strerror})') from None
    except (yaml.YAMLError, KeyError, TypeError):
        info = None
    if not isinstance(info, dict):
        raise InputError(f'{path}: not a rosbag2 metadata file')
    files = info.get('relative_file_paths', [])
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        raise InputError(f'{path}: relative_file_paths must be a list of file names')
    for name in files:
        # a bag lists files of its own folder; a metadata.yaml cannot point the reader elsewhere
        if Path(name).is_absolute() or '..' in Path(name).parts:
            raise InputError(f'{path}: relative_file_paths names a file outside the bag')
    # one file listed twice would be read twice: every try exported, relabelled, learnt twice
    seen = set()
    for name in files:
        key = os.path.normpath(name)
        if key in seen:
            raise InputError(f'{path}: relative_file_paths lists {name} twice')
        seen.add(key)
    return info
