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


def run(argv, timeout=1800):
    t = time.perf_counter()
    out = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    elapsed = time.perf_counter() - t
    try:
        result = json.loads(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else None
    except json.JSONDecodeError:
        result = out.stdout.strip()
    return {'argv': argv[1:], 'rc': out.returncode, 'elapsed_s': elapsed, 'result': result,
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
                    f"{r['elapsed_s']:.0f} s)\n\n```json\n"
                    f"{json.dumps(r['result'], indent=2, default=str)}\n```\n\n")
    print("[bench] wrote bench/results.md", file=sys.stderr)
    return 0 if all(r['rc'] == 0 for r in results.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
