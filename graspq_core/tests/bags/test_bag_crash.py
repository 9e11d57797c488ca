"""A writer killed at a random moment leaves a bag with every try it reported finished."""

import os
import random
import signal
import subprocess
import sys
import time

import pytest

from bag_helpers import assert_records_equal
from graspq_core.bags import read_tries
from graspq_core.bags.sample import sample_try

# writes sample tries (with streams) until killed; prints each try once write_try has returned
LOOP = """
import sys
from graspq_core.bags import BagWriter
from graspq_core.bags.sample import sample_stream, sample_try
writer = BagWriter(sys.argv[1], tries_per_file=3).open()
i = 0
while True:
    record = sample_try(i, seed=7)
    writer.write_try(record, sample_stream(record, rate=20.0))
    print('done', i, flush=True)
    i += 1
"""


@pytest.mark.parametrize('run', range(3))
def test_sigkill_leaves_every_finished_try(tmp_path, run):
    rng = random.Random(run)
    target = rng.randint(2, 7)
    path = tmp_path / 'killed'
    proc = subprocess.Popen([sys.executable, '-c', LOOP, str(path)], stdout=subprocess.PIPE,
                            text=True)
    finished = []
    try:
        deadline = time.monotonic() + 60
        while len(finished) < target and time.monotonic() < deadline:
            line = proc.stdout.readline()
            assert line, 'writer exited early'
            finished.append(int(line.split()[1]))
        time.sleep(rng.uniform(0.0, 0.12))  # somewhere inside the next try, write or merge
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.kill()
        proc.wait()
    assert len(finished) >= 2 and proc.returncode == -signal.SIGKILL
    back = read_tries(path)
    # tries finished after the last line read may be in too, but only whole and in order
    assert len(back) >= len(finished)
    for i, record in enumerate(back):
        assert_records_equal(sample_try(i, seed=7), record)
