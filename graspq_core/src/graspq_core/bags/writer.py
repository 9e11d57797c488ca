"""Crash-safe writing of experimental grasps (and what Foxglove needs to show them) to a bag.

Each finished try is written as its own complete MCAP file and committed by atomically replacing
``metadata.yaml``; every ``tries_per_file`` tries the per-try files are merged into one. A process
killed at any moment therefore leaves a bag whose ``metadata.yaml`` lists only complete files,
holding every try whose :meth:`BagWriter.write_try` returned. See docs/bags.md.
"""

import contextlib
import os
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from graspq_core.bags import metadata as meta
from graspq_core.bags.convert import (EXPERIMENTAL_GRASP, pose_stamped_dict, seconds_to_ns,
                                     time_dict, to_dict)
from graspq_core.bags.msgtypes import make_message, typestore
from graspq_core.bags.visual import transform_dict, try_markers, try_transforms
from graspq_core.errors import InputError

# key -> (topic, type, QoS profile); the order is the connection order in every file
TOPICS = {
    'experiments': ('/graspq/experiments', EXPERIMENTAL_GRASP, meta.qos_profile(depth=100)),
    'object_pose': ('/graspq/object_pose', 'geometry_msgs/msg/PoseStamped', meta.qos_profile()),
    'joint_states': ('/joint_states', 'sensor_msgs/msg/JointState', meta.qos_profile()),
    'markers': ('/graspq/grasp_markers', 'visualization_msgs/msg/MarkerArray',
                meta.qos_profile()),
    'tf': ('/tf', 'tf2_msgs/msg/TFMessage', meta.qos_profile(depth=100)),
    # latched like tf2's StaticTransformBroadcaster, so that replay re-offers it to late joiners
    'tf_static': ('/tf_static', 'tf2_msgs/msg/TFMessage',
                  meta.qos_profile(depth=1, durability='transient_local')),
}
TOPIC_NAMES = {key: spec[0] for key, spec in TOPICS.items()}
EXPERIMENTS_TOPIC = TOPICS['experiments'][0]
_INCOMING = '.incoming'


@dataclass
class TryStream:
    """Time series recorded during one try (all times: simulation seconds, as ``record.stamp``).

    tracked_poses : list of (t, Pose), the tracker's object pose estimates -> /graspq/object_pose
    true_object_poses : list of (t, Pose), the simulated object pose -> /tf (frame ``object``)
    hand_poses : list of (t, Pose), the hand base pose -> /tf (frame ``hand``)
    joint_states : list of (t, names, positions), radians / metres -> /joint_states
    """

    tracked_poses: list = field(default_factory=list)
    true_object_poses: list = field(default_factory=list)
    hand_poses: list = field(default_factory=list)
    joint_states: list = field(default_factory=list)


class BagWriter:
    """Write tries to a rosbag2 (Jazzy, MCAP) bag folder, one commit per try.

    Parameters
    ----------
    path : str or Path, the bag folder (must not exist unless ``append``)
    tries_per_file : int >= 1, per-try files are merged into one MCAP file this often
    max_file_bytes : int, merge earlier when the pending tries' messages exceed this size
    static_transforms : list of (parent, child, Pose), written to /tf_static at each file's start
        (e.g. the table or the arm base in ``world``)
    append : bool, continue an existing bag (a resumed campaign)
    custom_data : dict str -> str or None, written to ``custom_data`` of ``metadata.yaml`` (e.g.
        ``graspq_backend``: which robot backend executed the tries)

    Use as a context manager, or call :meth:`open` and :meth:`close`.
    """

    def __init__(self, path, tries_per_file=50, max_file_bytes=64 * 2**20,
                 static_transforms=(), append=False, custom_data=None):
        self.path = Path(path)
        self.custom_data = {str(k): str(v) for k, v in (custom_data or {}).items()}
        self.tries_per_file = tries_per_file
        self.max_file_bytes = max_file_bytes
        self.static_transforms = list(static_transforms)
        self.append = append
        self.tries_written = 0
        self._store: Any = None  # the type store, while open

    # -- lifecycle -------------------------------------------------------------------------
    def open(self):
        """Create (or reopen with ``append``) the bag folder; returns self."""
        if self._store is not None:
            return self
        if int(self.tries_per_file) < 1:
            raise InputError(f'tries_per_file must be >= 1, got {self.tries_per_file}')
        self._store = typestore()
        self._topics = [{'key': k, 'name': n, 'type': t, 'qos': q,
                         'hash': self._store.hash_rihs01(t),
                         'msgdef': self._store.generate_msgdef(t, ros_version=2)[0]}
                        for k, (n, t, q) in TOPICS.items()]
        for i, t in enumerate(self._topics):
            t['connection'] = _connection(i + 1, t)
            t['qos_text'] = meta.dump_yaml([t['qos']]).strip()
        self._files, self._counts, self._pending = [], {}, []
        self._seq, self._appended_tries = 0, 0
        if self.path.exists() and any(self.path.iterdir()):
            if not self.append:
                raise InputError(f'{self.path} exists already (use append to continue it)')
            self._reopen()
        else:
            self.path.mkdir(parents=True, exist_ok=True)
        self._static = [(0, 'tf_static', self._serialize('tf_static', {'transforms': [
            transform_dict(parent, child, pose, 0.0)
            for parent, child, pose in self.static_transforms]}))] \
            if self.static_transforms else []
        return self

    def __enter__(self):
        return self.open()

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Merge the pending per-try files and commit the final metadata."""
        if self._store is None:
            return
        if len(self._pending) > 1:
            self._merge()
        self._commit()
        shutil.rmtree(self.path / _INCOMING, ignore_errors=True)
        self._store = None

    # -- writing ---------------------------------------------------------------------------
    def write_try(self, record, stream=None):
        """Write one finished try; when this returns, the try survives a crash.

        Parameters
        ----------
        record : types.ExperimentalGrasp (``record.stamp`` is the try's end, simulation seconds)
        stream : TryStream, dict of its fields, or None (then the record's own poses and joints
            at ``record.stamp`` are written as the streams)
        """
        self.open()
        if isinstance(stream, dict):
            unknown = set(stream) - set(TryStream.__dataclass_fields__)
            if unknown:
                raise InputError(f'unknown stream field(s) {", ".join(sorted(unknown))}')
            stream = TryStream(**stream)
        stream = stream or TryStream()
        messages = self._try_messages(record, stream)
        entry, counts = self._write_file(messages)
        self._pending.append((entry, counts, messages))
        self.tries_written += 1
        self._commit()
        pending_bytes = sum(len(m[2]) for _, _, msgs in self._pending for m in msgs)
        if len(self._pending) >= self.tries_per_file or pending_bytes > self.max_file_bytes:
            self._merge()

    def _try_messages(self, record, stream):
        t_end = record.stamp
        out = [(seconds_to_ns(t_end), 'experiments',
                self._serialize('experiments', to_dict(record)))]
        tracked = stream.tracked_poses or [(t_end, record.estimated_object_pose)]
        out += [(seconds_to_ns(t), 'object_pose',
                 self._serialize('object_pose', pose_stamped_dict(p, t))) for t, p in tracked]
        joints = stream.joint_states or ([(t_end, record.joint_names, record.joint_positions)]
                                         if len(record.joint_names) else [])
        for t, names, positions in joints:
            out.append((seconds_to_ns(t), 'joint_states', self._serialize('joint_states', {
                'header': {'stamp': time_dict(t)}, 'name': [str(n) for n in names],
                'position': [] if positions is None else positions})))
        tf_times: dict[float, list] = {}
        for t, p in stream.true_object_poses:
            tf_times.setdefault(t, [None, None])[0] = p
        for t, p in stream.hand_poses:
            tf_times.setdefault(t, [None, None])[1] = p
        # the markers' stamp must find both frames at exactly that time
        tf_times[t_end] = [record.true_object_pose, record.hand_pose]
        out += [(seconds_to_ns(t), 'tf', self._serialize('tf', try_transforms(o, h, t)))
                for t, (o, h) in tf_times.items()]
        out.append((seconds_to_ns(t_end), 'markers',
                    self._serialize('markers', try_markers(record))))
        out.sort(key=lambda m: m[0])
        return out

    def _serialize(self, key, values):
        msgtype = TOPICS[key][1]
        return bytes(self._store.serialize_cdr(make_message(self._store, msgtype, values),
                                               msgtype))

    def _write_file(self, messages):
        # rosbags' MCAP storage writer, the one Writer(..., storage_plugin=MCAP) drives; used
        # directly because a graspq bag lists many files in one metadata.yaml that we compose
        # (and Writer's ruamel dumps cost ~0.15 s per file)
        name = f'{self.path.name}_{self._seq}'
        self._seq += 1
        tmp_dir = self.path / _INCOMING / name
        shutil.rmtree(tmp_dir, ignore_errors=True)
        try:
            tmp_dir.mkdir(parents=True)
            return self._write_file_in(tmp_dir, name, messages)
        except OSError as exc:
            # a full disk or a read-only folder: nothing half-written stays, the bag keeps the
            # tries it had, and the error names the bag
            raise OSError(exc.errno, exc.strerror, str(self.path)) from exc
        finally:
            shutil.rmtree(tmp_dir, ignore_errors=True)
            with contextlib.suppress(OSError):
                (self.path / _INCOMING).rmdir()   # only when empty

    def _write_file_in(self, tmp_dir, name, messages):
        from rosbags.rosbag2.enums import CompressionMode
        from rosbags.rosbag2.storage_mcap import McapWriter

        static = [(messages[0][0] if messages else 0, k, d) for _, k, d in self._static]
        storage = McapWriter(tmp_dir, CompressionMode.NONE)
        added = set()
        for t in self._topics:
            if t['type'] not in added:
                storage.add_msgtype(t['connection'])
                added.add(t['type'])
            storage.add_connection(t['connection'], t['qos_text'])
        counts: dict[str, int] = {}
        by_key = {t['key']: t for t in self._topics}
        for t_ns, key, data in static + messages:
            storage.write(by_key[key]['connection'], t_ns, data)
            counts[TOPICS[key][0]] = counts.get(TOPICS[key][0], 0) + 1
        times = [m[0] for m in static + messages] or [0]
        entry = {'path': f'{name}.mcap', 'start': min(times),
                 'duration': max(times) - min(times), 'count': sum(counts.values())}
        # each file embeds the metadata of itself alone, as rosbag2's MCAP plugin does per bag
        document = meta.compose([entry], self._topics, counts)
        storage.close(meta.VERSION, meta.dump_yaml(document['rosbag2_bagfile_information']))
        os.replace(tmp_dir / f'{name}.mcap', self.path / entry['path'])
        return entry, counts

    def _merge(self):
        if len(self._pending) < 2:
            self._files += [entry for entry, _, _ in self._pending]
            self._add_counts(c for _, c, _ in self._pending)
            self._pending = []
            return
        messages = sorted((m for _, _, msgs in self._pending for m in msgs), key=lambda m: m[0])
        entry, counts = self._write_file(messages)
        old = [e['path'] for e, _, _ in self._pending]
        self._files.append(entry)
        self._add_counts([counts])
        self._pending = []
        self._commit()
        # only now unreferenced; a crash before this leaves orphans that the next open removes
        for name in old:
            (self.path / name).unlink(missing_ok=True)

    def _add_counts(self, counts_list):
        for counts in counts_list:
            for topic, n in counts.items():
                self._counts[topic] = self._counts.get(topic, 0) + n

    def _commit(self):
        counts = dict(self._counts)
        for _, c, _ in self._pending:
            for topic, n in c.items():
                counts[topic] = counts.get(topic, 0) + n
        files = self._files + [e for e, _, _ in self._pending]
        document = meta.compose(files, self._topics, counts,
                                custom_data={**self.custom_data,
                                             'graspq_tries': str(self._appended_tries
                                                                 + self.tries_written)})
        meta.write_metadata(self.path, document)

    def _reopen(self):
        info = meta.read_metadata(self.path)
        if info.get('storage_identifier') != 'mcap':
            raise InputError(f'{self.path}: can only append to an MCAP bag')
        ours = {t['name']: t['type'] for t in self._topics}
        for t in info.get('topics_with_message_count', []):
            tm = t['topic_metadata']
            if tm['name'] in ours and ours[tm['name']] != tm['type']:
                raise InputError(f'{self.path}: topic {tm["name"]} has type {tm["type"]}')
            self._counts[tm['name']] = int(t['message_count'])
        listed = {f['path'] for f in info.get('files', [])}
        self._files = [{'path': f['path'],
                        'start': int(f['starting_time']['nanoseconds_since_epoch']),
                        'duration': int(f['duration']['nanoseconds']),
                        'count': int(f['message_count'])} for f in info.get('files', [])]
        seqs = [-1]
        for p in self.path.glob('*.mcap'):
            m = re.fullmatch(re.escape(self.path.name) + r'_(\d+)\.mcap', p.name)
            if m:
                seqs.append(int(m.group(1)))
            if p.name not in listed:
                p.unlink()  # left by a crash between writing a file and committing it
        self._seq = max(seqs) + 1
        shutil.rmtree(self.path / _INCOMING, ignore_errors=True)
        custom = info.get('custom_data') or {}
        self._appended_tries = int(custom.get('graspq_tries',
                                              self._counts.get(EXPERIMENTS_TOPIC, 0)))


def _connection(cid, topic):
    from rosbags.interfaces import (Connection, ConnectionExtRosbag2, MessageDefinition,
                                    MessageDefinitionFormat)

    ext = ConnectionExtRosbag2(serialization_format='cdr',
                               offered_qos_profiles=[meta.rosbags_qos(topic['qos'])])
    return Connection(id=cid, topic=topic['name'], msgtype=topic['type'],
                      msgdef=MessageDefinition(MessageDefinitionFormat.MSG, topic['msgdef']),
                      digest=topic['hash'], msgcount=0, ext=ext, owner=None)
