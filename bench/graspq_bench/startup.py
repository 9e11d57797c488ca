"""``graspq bench startup``: how long the ``graspq`` command takes to answer (target < 0.5 s).

Each command runs ``--repeat`` times in a new process (one untimed run first, so the files are in
the OS cache), median kept: ``graspq --help``, ``graspq objects list``, ``graspq hands list``, and
``python -c pass`` (the interpreter's own start-up, part of every figure).

Includes: interpreter start-up, imports, parser building, the command's work and output (to a
pipe). Leaves out: a cold file cache (first run after boot or install).
"""

import json
import os
import statistics
import subprocess
import sys
import time

TARGET = 0.5
COMMANDS = (('python -c pass', [sys.executable, '-c', 'pass']),
            ('graspq --help', ['graspq', '--help']),
            ('graspq objects list', ['graspq', 'objects', 'list']),
            ('graspq hands list', ['graspq', 'hands', 'list']))


def add_arguments(p):
    p.add_argument('--repeat', type=int, default=7)


def _timed(argv):
    start = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True,
                   timeout=120)
    return time.perf_counter() - start


def run(args):
    graspq = os.path.join(os.path.dirname(sys.executable), 'graspq')
    rows = []
    for name, argv in COMMANDS:
        argv = [graspq if a == 'graspq' else a for a in argv]
        _timed(argv)
        times = [_timed(argv) for _ in range(args.repeat)]
        rows.append({'command': name, 'median_s': statistics.median(times), 'all_s': times})
    by = {r['command']: r['median_s'] for r in rows}
    ok = by['graspq --help'] < TARGET and by['graspq objects list'] < TARGET
    out = {'bench': 'startup', 'rows': rows, 'target_s': TARGET, 'targets_met': ok,
           'load_average_1min': os.getloadavg()[0],
           'includes': 'a new interpreter per run, imports, parser, the command and its output',
           'leaves_out': 'a cold file cache (one untimed run first)'}
    if args.json:
        print(json.dumps(out))
        return 0 if ok else 1
    print(f'graspq bench startup: median of {args.repeat} runs, each a new process; 1-min load '
          f'{out["load_average_1min"]:.1f}')
    for r in rows:
        print(f'  {r["command"]:<22} {r["median_s"]:.3f} s')
    print(f'  target: --help and objects list < {TARGET} s: {"ok" if ok else "NOT met"}')
    print(f'  includes: {out["includes"]}; leaves out: {out["leaves_out"]}')
    return 0 if ok else 1
