"""`make bench`: run every benchmark and write the figures to bench/results.md (and .json).

Speed targets live here, not in unit tests. Each bench runs as `graspq bench NAME --json` in its
own process; the RankGrasps latency bench (`rank`) needs ROS and runs the node suite.
"""

import json
import os
import platform
import subprocess
import sys
import time

from graspq_bench import BENCHES, MANUAL

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _scope(name, record):
    """What a bench's figures include and leave out: its SCOPE, else its own JSON fields."""
    import importlib
    result = record.get('result')
    if isinstance(result, dict) and 'includes' in result:
        return {'includes': result['includes'], 'leaves_out': result.get('leaves_out', '')}
    try:
        module = importlib.import_module(f'graspq_bench.{BENCHES[name]}')
    except ImportError:
        return None
    return getattr(module, 'SCOPE', None)


def run(argv, timeout=1800):
    load = os.getloadavg()[0]
    date = time.strftime('%Y-%m-%d %H:%M:%S %Z')
    t = time.perf_counter()
    out = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    elapsed = time.perf_counter() - t
    try:
        result = json.loads(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else None
    except json.JSONDecodeError:
        result = out.stdout.strip()
    return {'argv': argv[1:], 'rc': out.returncode, 'elapsed_s': elapsed, 'result': result,
            'date': date, 'load_average_1min': load,
            'stderr_tail': out.stderr.strip().splitlines()[-3:] if out.returncode else []}


def main():
    names = sys.argv[1:] or [n for n in BENCHES if n not in MANUAL]
    graspq = os.path.join(os.path.dirname(sys.executable), 'graspq')
    previous = os.path.join(ROOT, 'bench', 'results.json')
    results = {}
    if sys.argv[1:] and os.path.isfile(previous):  # a partial run updates the named benches only
        with open(previous) as f:
            results = json.load(f)['results']
    for name in names:
        print(f'[bench] {name} ...', file=sys.stderr, flush=True)
        results[name] = run([graspq, 'bench', name, '--json'])
        print(f'[bench] {name}: rc={results[name]["rc"]} {results[name]["elapsed_s"]:.0f} s',
              file=sys.stderr)
    os.makedirs(os.path.join(ROOT, 'bench'), exist_ok=True)
    meta = {'date': time.strftime('%Y-%m-%d %H:%M:%S %Z'), 'machine': platform.node(),
            'cpus': os.cpu_count(), 'python': platform.python_version()}
    with open(os.path.join(ROOT, 'bench', 'results.json'), 'w') as f:
        json.dump({'meta': meta, 'results': results}, f, indent=2, default=str)
    with open(os.path.join(ROOT, 'bench', 'results.md'), 'w') as f:
        f.write(f"# Benchmark results\n\n{meta['date']}, {meta['cpus']} cores, Python "
                f"{meta['python']}. Written by `make bench` (bench/graspq_bench/run_all.py).\n\n")
        for name, r in results.items():
            f.write(f"## {name}\n\n`{' '.join(r['argv'])}` (rc {r['rc']}, "
                    f"{r['elapsed_s']:.0f} s, {r.get('date', meta['date'])}, 1-min load "
                    f"{r.get('load_average_1min', float('nan')):.1f} before the run)\n\n")
            scope = _scope(name, r)
            if scope:
                f.write(f"Includes: {scope['includes']}. Leaves out: {scope['leaves_out']}.\n\n")
            f.write("```json\n"
                    f"{json.dumps(r['result'], indent=2, default=str)}\n```\n\n")
    print("[bench] wrote bench/results.md", file=sys.stderr)
    return 0 if all(r['rc'] == 0 for r in results.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
