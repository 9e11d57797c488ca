"""Where executed tries go: the try table ``tries.csv`` and a rosbag2 bag, written crash-safely.

The process that collects the tries (the campaign's driver; workers never write) appends each
finished cluster to the table and flushes it before writing the same tries to the bag, so a kill
in between leaves a try in the table but not in the bag, never the reverse; a resumed campaign
skips the clusters already in the table and appends to the bag. Workers keep their own simulation
clocks, so the bag's tries are laid end to end on one timeline in arrival order (1 s apart,
continuing after the last message of an appended bag) and replay one after the other.
"""

import copy
import csv
import math
import os
from pathlib import Path
from typing import Any

from graspq_core.constants import SCORES
from graspq_core.datasets_io import TRY_COLUMNS, read_tries_csv, try_row, write_tries_csv
from graspq_core.labels import label, labels_by

#: s between consecutive tries on the bag's timeline
GAP = 1.0


def done_clusters(table):
    """Cluster ids already in a try table (empty for a missing table)."""
    if not os.path.isfile(table):
        return set()
    with open(table, newline='', encoding='utf-8') as f:
        return {row['cluster_id'] for row in csv.DictReader(f) if row.get('cluster_id')}


def bag_end(bag):
    """s, the last message time of an existing bag (0 for a new or empty one)."""
    from graspq_core.bags import bag_info
    if not (Path(bag) / 'metadata.yaml').exists():
        return 0.0
    return bag_info(bag)['end_ns'] * 1e-9


class TryLog:
    """Appends clusters of tries to a try table and, optionally, a bag.

    Parameters
    ----------
    table : path of ``tries.csv`` (appended to; the header is written when it is new)
    bag : path of a bag folder or None (appended to)
    static_transforms : list of (parent, child, Pose) for the bag's /tf_static
    candidate_metrics : dict (candidate id, orientation id) -> dict metric -> value: the static
        closure's metrics in the try's resting pose, the ``cand_*`` columns

    Attributes
    ----------
    counts : dict score -> tries written; tries : int; sim_s : float, simulated seconds written
    """

    def __init__(self, table, bag=None, static_transforms=(), candidate_metrics=None):
        self.table = Path(table)
        self.bag = bag
        self.static_transforms = list(static_transforms)
        self.candidate_metrics = candidate_metrics or {}
        self.counts = dict.fromkeys(SCORES, 0)
        self.tries = 0
        self.sim_s = 0.0
        # opened by __enter__
        self._file: Any = None
        self._csv: Any = None
        self._writer: Any = None
        self._clock = 0.0

    def __enter__(self):
        self.table.parent.mkdir(parents=True, exist_ok=True)
        new_file = not self.table.exists() or self.table.stat().st_size == 0
        self._file = open(self.table, 'a', newline='', encoding='utf-8')
        self._csv = csv.DictWriter(self._file, fieldnames=list(TRY_COLUMNS))
        if new_file:
            self._csv.writeheader()
        if self.bag is not None:
            from graspq_core.bags import BagWriter
            self._clock = bag_end(self.bag)
            self._writer = BagWriter(self.bag, append=True,
                                     static_transforms=self.static_transforms).open()
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def write_cluster(self, results):
        """Append one finished cluster (list of protocol.TryResult): table first, then bag."""
        cluster_label = label([r.record.score for r in results])
        for r in results:
            key = (r.record.candidate_id, int(r.record.orientation_id))
            row = try_row(r.record, self.candidate_metrics.get(key), cluster_label=cluster_label)
            self._csv.writerow({k: _cell(v) for k, v in row.items()})
            self.counts[r.record.score] += 1
            self.sim_s += r.sim_time
            self.tries += 1
        self._file.flush()
        if self._writer is not None:
            for r in results:
                self._writer.write_try(*self._on_timeline(r))

    def _on_timeline(self, result):
        """(record, stream) of a try shifted to start :data:`GAP` s after the last one."""
        record = copy.copy(result.record)
        delta = self._clock + GAP - (record.stamp - result.sim_time)
        record.stamp = record.stamp + delta
        self._clock = record.stamp
        stream = None
        if result.stream is not None:
            stream = {key: [(t + delta,) + tuple(rest) for t, *rest in values]
                      for key, values in result.stream.items()}
        return record, stream


def label_groups(table):
    """Fill in ``group_label`` of every row of a try table (groups span its clusters).

    Returns
    -------
    rows : list of dict, the table as rewritten (atomically); groups : dict group id -> label
    """
    rows = read_tries_csv(str(table)) if os.path.isfile(table) else []
    groups = labels_by((r['group_id'] for r in rows), (r['score'] for r in rows))
    for row in rows:
        row['group_label'] = groups.get(row['group_id'], '')
    if rows:
        write_tries_csv(rows, table)
    return rows, groups


def _cell(value):
    if isinstance(value, float) and math.isnan(value):
        return ''
    return value
