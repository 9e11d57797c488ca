"""``graspq metrics`` (the ten metrics of grasps in JSON) and ``graspq thresholds`` (derive or
show normalisation thresholds)."""

import json
import sys

from graspq_core.errors import InputError
from graspq_core.files import check_input_file
from graspq_core.cli.ranges import COUNT, PERCENTILE, integer, real


#: Largest JSON input of ``graspq metrics`` (bytes): 10,000 grasps of 20 contacts is ~10 MB.
MAX_INPUT_BYTES = 256 * 2 ** 20


def _read_json(path):
    where = 'stdin' if path == '-' else path
    try:
        if path == '-':
            stream = getattr(sys.stdin, 'buffer', None)
            raw = (stream.read(MAX_INPUT_BYTES + 1) if stream is not None
                   else sys.stdin.read(MAX_INPUT_BYTES + 1).encode('utf-8', 'surrogatepass'))
        else:
            check_input_file(path, 'JSON file')
            with open(path, 'rb') as f:
                raw = f.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise InputError(f'cannot read {path}: {exc.strerror}') from None
    if len(raw) > MAX_INPUT_BYTES:
        raise InputError(f'{where} is larger than {MAX_INPUT_BYTES // 2 ** 20} MiB')
    try:
        text = raw.decode('utf-8')
    except UnicodeDecodeError as exc:
        raise InputError(f'{where} is not UTF-8 text (byte {exc.start})') from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f'{where} is not JSON: {exc.msg} '
                         f'(line {exc.lineno}, column {exc.colno})') from None
    except RecursionError:
        raise InputError(f'{where} is not a grasp: JSON nested too deeply') from None
    except ValueError:  # an integer of more digits than Python converts (4300)
        raise InputError(f'{where} is not usable JSON: a number has too many digits') from None


def _normalizer(path):
    from graspq_core.metrics import Normalizer
    return Normalizer.default() if path is None else Normalizer.from_file(path)


def _metrics(args):
    from graspq_core.metrics import evaluate_batch, evaluate_input
    doc = _read_json(args.input)
    normalizer = _normalizer(args.thresholds)
    if isinstance(doc, dict):
        out = evaluate_input(doc, normalizer).to_dict()
    elif isinstance(doc, list):
        results = evaluate_batch(doc, jobs=args.jobs, normalizer=normalizer,
                                 progress=len(doc) >= 1000)
        out = [r.to_dict() for r in results]
    else:
        raise InputError('input must be a JSON object (one grasp) or an array (a batch)')
    json.dump(out, sys.stdout, indent=args.indent, allow_nan=False)
    sys.stdout.write('\n')
    return 0


def _read_table(path):
    import pandas as pd
    try:
        return pd.read_csv(sys.stdin if path == '-' else path)
    except OSError as exc:
        raise InputError(f'cannot read {path}: {exc.strerror}') from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f'{path} is not a CSV table: {str(exc).splitlines()[0]}') from None


def _derive(args):
    from graspq_core.metrics import Normalizer
    table = _read_table(args.table)
    normalizer = Normalizer(method=args.method, low=args.low, high=args.high, k=args.k).fit(table)
    normalizer.source_ = f'{normalizer.source_} of {args.table}'
    for name, why in normalizer.skipped_.items():
        print(f'graspq thresholds: {name} skipped: {why}', file=sys.stderr)
    doc = normalizer.to_dict()
    if args.output:
        normalizer.to_file(args.output)
    if args.json or not args.output:
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write('\n')
    return 0


def _show(args):
    from graspq_core.metrics.normalization import METRIC_NAMES
    doc = _normalizer(args.file).to_dict()
    if args.json:
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write('\n')
        return 0
    print(f'# {doc["source"]}')
    print(f'{"metric":<7}{"t_min":>12}{"t_max":>12}{"t50":>9}')
    for name in METRIC_NAMES:
        entry = doc['metrics'].get(name)
        if entry is None:
            print(f'{name:<7}{"-":>12}{"-":>12}{"-":>9}')
        else:
            print(f'{name:<7}{entry["t_min"]:>12.6g}{entry["t_max"]:>12.6g}{entry["t50"]:>9.4f}')
    return 0


def register(subparsers):
    parser = subparsers.add_parser(
        'metrics', help='the ten quality metrics of grasps given as JSON',
        description='Evaluate QA1..QD2, force closure, normalised values and grades. A JSON '
                    'object is one grasp, an array is a batch (a bad entry gets an "error" key).')
    parser.add_argument('--input', default='-', metavar='FILE',
                        help='JSON grasp or array of grasps; - for stdin (default)')
    parser.add_argument('--thresholds', default=None, metavar='FILE',
                        help='thresholds file for normalisation (default: thesis P10/P90)')
    parser.add_argument('--jobs', type=COUNT, default=None,
                        help='worker processes for batches (default: all cores)')
    parser.add_argument('--indent', type=integer(0, 16), default=None,
                        help='indent the JSON output')
    parser.add_argument('--json', action='store_true',
                        help='accepted for uniformity: the output is always JSON')
    parser.set_defaults(func=_metrics)

    parser = subparsers.add_parser(
        'thresholds', help='derive or show normalisation thresholds',
        description='Thresholds T_min, T_max, T50 per metric for normalisation and grades.')
    sub = parser.add_subparsers(dest='thresholds_command', metavar='ACTION', required=True)
    derive = sub.add_parser('derive', help='derive a thresholds file from a CSV of metric values',
                            description='Columns named QA1..QD2 are used; others are ignored.')
    derive.add_argument('table', help='CSV table with metric columns; - for stdin')
    derive.add_argument('--method', choices=('percentiles', 'range', 'mean_std'),
                        default='percentiles', help='how to pick T_min, T_max')
    derive.add_argument('--low', type=PERCENTILE, default=10.0,
                        help='lower percentile (default 10)')
    derive.add_argument('--high', type=PERCENTILE, default=90.0,
                        help='upper percentile (default 90)')
    derive.add_argument('--k', type=real(0.0, low_open=True), default=1.0,
                        help='std multiple for mean_std')
    derive.add_argument('-o', '--output', metavar='FILE', help='write the thresholds JSON here')
    derive.add_argument('--json', action='store_true', help='also print the JSON on stdout')
    derive.set_defaults(func=_derive)
    show = sub.add_parser('show', help='print a thresholds file (default: the thesis one)')
    show.add_argument('file', nargs='?', default=None, help='thresholds JSON file')
    show.add_argument('--json', action='store_true', help='print the JSON document')
    show.set_defaults(func=_show)
