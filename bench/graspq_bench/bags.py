"""``graspq bench bags``: bag writing and reading speed on sample tries.

Prints the wall time per committed try (with and without a 15 s stream at 10 Hz: tracked poses,
joint states, tf), tries per second read back and bytes per try.
"""

import json
import tempfile
import time
from pathlib import Path


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('BagWriter.write_try of sample tries (with and without a 15 s stream) and '
                 'read_tries of the bag'),
    'leaves_out': ('opening the writer and its final flush (outside the timed writes); '
                   'executing tries')}


def run(args):
    from graspq_core.bags import BagWriter, read_tries, typestore
    from graspq_core.bags.sample import sample_stream, sample_try

    budget = getattr(args, 'seconds', None) or 3.0
    typestore()
    figures = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, with_stream in (('try', False), ('try_with_stream', True)):
            path = Path(tmp) / label
            records, elapsed = [], 0.0
            with BagWriter(path) as writer:
                while elapsed < budget:
                    record = sample_try(len(records))
                    stream = sample_stream(record) if with_stream else None
                    t0 = time.perf_counter()
                    writer.write_try(record, stream)
                    elapsed += time.perf_counter() - t0
                    records.append(record)
            size = sum(p.stat().st_size for p in path.glob('*.mcap'))
            t0 = time.perf_counter()
            n = len(read_tries(path))
            read_s = time.perf_counter() - t0
            figures[label] = {'tries': len(records),
                              'write_ms_per_try': 1e3 * elapsed / len(records),
                              'read_tries_per_s': n / read_s, 'bytes_per_try': size / n}
    if getattr(args, 'json', False):
        print(json.dumps(figures, indent=2))
    else:
        for label, f in figures.items():
            print(f'{label:16s} write {f["write_ms_per_try"]:7.2f} ms/try   read '
                  f'{f["read_tries_per_s"]:8.0f} tries/s   {f["bytes_per_try"] / 1024:7.1f} KiB/try'
                  f'   ({f["tries"]} tries)')
    return 0
