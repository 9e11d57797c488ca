"""The bad-input corpus (test/corpus/*.yaml) against the live suite and the graspq command.

Every bad service request, action goal, parameter change, topic message, CLI call and bag must be
answered with a clear one-line error (or, for topics, survived), and each is followed by the good
request of the same kind, which must still get exactly the reference answer recorded before the
corpus ran. `python test/test_corpus.py` prints the case counts per kind.
"""

import array
import copy
import io
import math
import os
from pathlib import Path
import re
import subprocess
import sys
import time

import pytest
import yaml

from conftest import call, graspq_exe, HAND, OBJECT, resting_pose, wait_for, world_pose

CORPUS = Path(__file__).resolve().parent / 'corpus'
sys.path.insert(0, str(CORPUS))
KINDS = ('services', 'actions', 'params', 'topics', 'cli', 'replayer')


def load(kind):
    return yaml.safe_load((CORPUS / f'{kind}.yaml').read_text())


def case_ids(kind):
    return [c['id'] for c in load(kind)]


# --- messages -------------------------------------------------------------------------------------

#: The evaluator's note of how many closings its closure cache answered: it depends on what the
#: node served before, not on the request.
CACHE_NOTE = re.compile(r' \(\d+ closings from the closure cache\)$')


def canon(x):
    """A comparable form of a message: nested tuples, NaN made equal, header stamps and the
    evaluator's closure cache note left out."""
    if hasattr(x, 'get_fields_and_field_types'):
        return tuple((f, canon(getattr(x, f)) if f != 'message' or not isinstance(
            getattr(x, f), str) else CACHE_NOTE.sub('', getattr(x, f)))
            for f in x.get_fields_and_field_types() if f != 'stamp')
    if isinstance(x, (list, tuple, array.array)) or type(x).__name__ == 'ndarray':
        return tuple(canon(v) for v in x)
    if isinstance(x, float) and math.isnan(x):
        return 'NaN'
    return x


def _step(obj, part):
    return obj[int(part)] if part.isdigit() else getattr(obj, part)


def set_path(msg, path, value):
    parts = path.split('.')
    obj = msg
    for part in parts[:-1]:
        obj = _step(obj, part)
    last = parts[-1]
    current = _step(obj, last)
    if isinstance(current, float) and isinstance(value, int):
        value = float(value)
    if last.isdigit():
        obj[int(last)] = value
    else:
        setattr(obj, last, value)


def edited(base, case):
    msg = copy.deepcopy(base)
    for path, value in (case.get('set') or {}).items():
        set_path(msg, path, value)
    for path, n in (case.get('repeat') or {}).items():
        parts = path.split('.')
        obj = msg
        for part in parts[:-1]:
            obj = _step(obj, part)
        items = list(getattr(obj, parts[-1]))
        setattr(obj, parts[-1], (items * (n // len(items) + 1))[:n])
    return msg


def substitute(value, files):
    if isinstance(value, str):
        return re.sub(r'\$\{(\w+)\}', lambda m: files[m.group(1)], value)
    if isinstance(value, list):
        return [substitute(v, files) for v in value]
    if isinstance(value, dict):
        return {k: substitute(v, files) for k, v in value.items()}
    return value


def one_clear_line(text):
    assert text and '\n' not in text.strip(), f'not one line: {text!r}'
    assert 'Traceback' not in text and len(text) <= 300, text
    assert 'internal error' not in text, f'an unchecked input reached the code: {text}'


def neutral(message, case):
    """The message with the case's own string values masked (for `same_as`)."""
    for value in (case.get('set') or {}).values():
        if isinstance(value, str) and value:
            message = message.replace(value, '<name>')
    return message


# --- the corpus' world ----------------------------------------------------------------------------

@pytest.fixture(scope='module')
def corpus(suite, tmp_path_factory):
    """Fixture files, the good requests of every kind and their reference answers."""
    import fixtures
    from graspq_msgs.srv import EvaluateGrasps, GenerateCandidates, PredictGrasps, RankGrasps
    files = fixtures.build(suite['data'], tmp_path_factory.mktemp('outside'))
    files['long_name'] = 'x' * 300
    from graspq_core.learning.persistence import default_model_path
    files['default_model'] = str(default_model_path())
    node = suite['node']
    gen = GenerateCandidates.Request(object_id=OBJECT, hand=HAND, max_candidates=16, seed=0,
                                     quiet=True)
    gen_ref = call(node, GenerateCandidates, '/graspq/generate_candidates', gen)
    assert gen_ref.success, gen_ref.message
    candidates = list(gen_ref.candidates.candidates)
    files['first_id'] = candidates[0].id
    ev = EvaluateGrasps.Request(object_id=OBJECT, candidates=candidates[:4])
    ev_all = call(node, EvaluateGrasps, '/graspq/evaluate_grasps',
                  EvaluateGrasps.Request(object_id=OBJECT, candidates=candidates))
    closed = [e for e in ev_all.evaluations if e.closure_status == 0]
    assert len(closed) >= 2, ev_all.message
    pr = PredictGrasps.Request(evaluations=closed[:4])
    # at the object's resting pose on the table: a pose inside the table (z = 0) ranks nothing,
    # and an empty reference would prove nothing about the answers after a bad input
    rk = RankGrasps.Request(object_id=OBJECT, hand=HAND, max_grasps=3, max_candidates=16, seed=3,
                            object_pose=resting_pose(OBJECT))
    good = {'generate_candidates': (GenerateCandidates, gen),
            'evaluate_grasps': (EvaluateGrasps, ev),
            'predict_grasps': (PredictGrasps, pr),
            'rank_grasps': (RankGrasps, rk)}
    refs = {}
    for name, (srv, req) in good.items():
        refs[name] = call(node, srv, f'/graspq/{name}', req)
        assert refs[name].success, refs[name].message
    assert refs['rank_grasps'].grasps, refs['rank_grasps'].message   # a ranking to compare
    from graspq_core.bags import read_tries
    from graspq_nodes.conversions import experimental_grasp_to_msg
    record = read_tries(str(fixtures.SAMPLE_BAG))[0]
    return {'files': files, 'good': good, 'refs': refs, 'candidates': candidates,
            'evaluations': closed, 'experiment': experimental_grasp_to_msg(record),
            'messages': {}}


def check_good(suite, corpus, names=None):
    """The good request of each named service still gets exactly its reference answer."""
    for name in names or corpus['good']:
        srv, req = corpus['good'][name]
        answer = call(suite['node'], srv, f'/graspq/{name}', req, timeout=120)
        assert answer.success, f'{name} after a bad input: {answer.message}'
        assert canon(answer) == canon(corpus['refs'][name]), f'{name} answers differently now'


def case(kind, case_id):
    return next(c for c in load(kind) if c['id'] == case_id)


# --- services -------------------------------------------------------------------------------------

@pytest.mark.ros
@pytest.mark.parametrize('case_id', case_ids('services'))
def test_bad_service_request(suite, corpus, case_id):
    c = substitute(case('services', case_id), corpus['files'])
    srv, good = corpus['good'][c['service']]
    request = edited(good, c)
    answer = call(suite['node'], srv, f'/graspq/{c["service"]}', request, timeout=120)
    assert not answer.success, f'{case_id} was accepted'
    one_clear_line(answer.message)
    assert re.search(c['expect'], answer.message), answer.message
    if 'same_as' in c:
        other = substitute(case('services', c['same_as']), corpus['files'])
        second = call(suite['node'], srv, f'/graspq/{other["service"]}', edited(good, other))
        assert neutral(answer.message, c) == neutral(second.message, other)
    check_good(suite, corpus, [c['service']])


# --- the action -----------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def good_goal():
    from conftest import top_down_goal
    return top_down_goal(1, 1)


@pytest.mark.ros
@pytest.mark.parametrize('case_id', case_ids('actions'))
def test_bad_goal(suite, corpus, good_goal, case_id):
    from conftest import execute
    c = substitute(case('actions', case_id), corpus['files'])
    result = execute(suite, edited(good_goal, c), timeout=120)
    assert suite['last_status'] == 6, f'{case_id}: status {suite["last_status"]}'  # ABORTED
    assert not result.success and not result.tries
    one_clear_line(result.message)
    assert re.search(c['expect'], result.message), result.message
    again = execute(suite, good_goal, timeout=120)
    assert again.success and len(again.tries) == 1, (
        again.message + ': ' + ', '.join(f'{t.reason} at {t.last_step.value}' for t in again.tries))
    # the try of the good goal is a scored execution of its candidate, and it is in the bag
    (try_,) = again.tries
    assert try_.score.value in (1, 2) and try_.candidate_id == good_goal.candidate.id, try_.reason
    assert try_.contacts and try_.last_step.value >= 6   # closed on the object and lifted
    from graspq_core.bags import read_tries
    assert try_.try_id in {r.try_id for r in read_tries(again.bag_path)}


# --- parameters -----------------------------------------------------------------------------------

def _parameter(name, value):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    v = ParameterValue()
    if isinstance(value, bool):
        v.type, v.bool_value = ParameterType.PARAMETER_BOOL, value
    elif isinstance(value, int):
        v.type, v.integer_value = ParameterType.PARAMETER_INTEGER, value
    elif isinstance(value, float):
        v.type, v.double_value = ParameterType.PARAMETER_DOUBLE, value
    elif isinstance(value, list):
        v.type, v.string_array_value = ParameterType.PARAMETER_STRING_ARRAY, value
    else:
        v.type, v.string_value = ParameterType.PARAMETER_STRING, value
    return Parameter(name=name, value=v)


def set_parameters(suite, node_name, values):
    from rcl_interfaces.srv import SetParameters
    req = SetParameters.Request(parameters=[_parameter(k, v) for k, v in values.items()])
    return call(suite['node'], SetParameters, f'/graspq/{node_name}/set_parameters',
                req).results[0]


@pytest.mark.ros
@pytest.mark.parametrize('case_id', case_ids('params'))
def test_bad_parameter(suite, corpus, case_id):
    c = substitute(case('params', case_id), corpus['files'])
    result = set_parameters(suite, c['node'], c['set'])
    assert not result.successful, f'{case_id} was accepted'
    one_clear_line(result.reason)
    assert re.search(c['expect'], result.reason), result.reason
    if 'same_as' in c:
        other = substitute(case('params', c['same_as']), corpus['files'])
        second = set_parameters(suite, other['node'], other['set'])
        assert neutral(result.reason, c) == neutral(second.reason, other)
    check_good(suite, corpus, ['predict_grasps', 'rank_grasps'])


# --- topics ---------------------------------------------------------------------------------------

def _topic_base(corpus, base):
    from graspq_msgs.msg import GraspCandidateArray, GraspEvaluationArray
    if base == 'candidates':
        return GraspCandidateArray(candidates=corpus['candidates'][:4])
    if base == 'evaluations':
        return GraspEvaluationArray(evaluations=corpus['evaluations'][:4])
    if base == 'experiment':
        return corpus['experiment']
    return world_pose()


@pytest.mark.ros
@pytest.mark.parametrize('case_id', case_ids('topics'))
def test_bad_topic_message(suite, corpus, case_id):
    from graspq_nodes import qos
    c = substitute(case('topics', case_id), corpus['files'])
    msg = edited(_topic_base(corpus, c['base']), c)
    profile = qos.LATCHED if c['topic'] in ('candidates', 'evaluations') else qos.RECORDS
    if c['base'] == 'pose':
        profile = qos.POSE
    node = suite['node']
    pub = node.create_publisher(type(msg), f'/graspq/{c["topic"]}', profile)
    try:
        assert wait_for(lambda: pub.get_subscription_count() > 0, 10), 'no subscriber'
        for _ in range(3):
            pub.publish(msg)
            time.sleep(0.1)
        time.sleep(0.5)
    finally:
        node.destroy_publisher(pub)
    assert 'exited with' not in suite['proc'].output()
    if c['base'] == 'pose':
        check_pose_kept(suite)
    check_good(suite, corpus)


def check_pose_kept(suite):
    """After a bad pose the tracker still tracks the true pose, and the ranker plans at it."""
    from geometry_msgs.msg import PoseStamped
    node = suite['node']
    truths, tracked = [], []
    subs = [node.create_subscription(PoseStamped, '/graspq/sim/object_pose_true', truths.append,
                                     10),
            node.create_subscription(PoseStamped, '/graspq/object_pose', tracked.append, 10)]
    try:
        assert wait_for(lambda: len(truths) >= 2 and len(tracked) >= 3, 20), \
            (len(truths), len(tracked))
    finally:
        for sub in subs:
            node.destroy_subscription(sub)
    truth = truths[-1].pose.position
    for msg in tracked:
        p = msg.pose.position
        assert msg.header.frame_id == 'world'
        # the tracker's noise is millimetres: a pose 5 cm off is not of this object
        assert math.dist((p.x, p.y, p.z), (truth.x, truth.y, truth.z)) < 0.05, (p, truth)
    from conftest import rank
    answer = rank(node, max_grasps=1, max_candidates=16)   # at the tracked pose
    assert answer.success and answer.grasps, answer.message
    z = answer.grasps[0].hand_pose.pose.position.z
    assert math.isfinite(z) and z > truth.z - 0.05, (z, truth)


# --- the graspq command ---------------------------------------------------------------------------

@pytest.mark.parametrize('case_id', case_ids('cli'))
def test_bad_cli_input(corpus_files, case_id, capsys, monkeypatch, good_cli):
    from graspq_core.cli import main
    c = substitute(case('cli', case_id), corpus_files)
    reference_of, good_cli_answer = good_cli
    key, reference = reference_of(c['argv'])
    if 'stdin' in c:
        monkeypatch.setattr(sys, 'stdin', io.TextIOWrapper(open(c['stdin'], 'rb')))
    status = main(c['argv'])
    err = capsys.readouterr().err
    assert status == 2, f'{case_id}: exit {status}: {err}'
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    command = c['argv'][0]
    assert lines[0].startswith(f'graspq {command}: error: '), lines[0]
    one_clear_line(lines[0])
    assert re.search(c['expect'], lines[0]), lines[0]
    # and the same command, given good input, answers exactly as it did before the bad one
    assert good_cli_answer(key) == reference, f'graspq {key} answers differently now'


def _good_cli(files, out):
    """The good invocation of each command the cases use: (argv, output path or None)."""
    sample = str(files['sample_bag'])
    return {
        'metrics': (['metrics', '--input', str(files['json_good'])], None),
        'bag info': (['bag', 'info', sample, '--json'], None),
        'bag export': (['bag', 'export', sample, '--out', str(out / 'good.csv')],
                       out / 'good.csv'),
        'generate': (['generate', '--object', 'box', '--hand', 'barrett', '--max', '3', '--out',
                      str(out / 'generated')], out / 'generated'),
        'objects show': (['objects', 'show', 'box', '--json'], None),
        'hands constants': (['hands', 'constants', 'barrett'], None),
        'score': (['score', '--model', files['default_model'], '--data',
                   str(files['good_tries'])], None),
        'rank': (['rank', '--object', 'box', '--hand', 'barrett', '--candidates', '8', '--top',
                  '2', '--json'], None),
        'relabel': (['relabel', sample, '--out', str(out / 'relabelled'), '--json'],
                    out / 'relabelled'),
        'run': (['run', '--list', 'graspq_nodes'], None),
        # a good `graspq up` starts nodes until Ctrl-C (test_faults and the suite run it)
        'up': (['up', '--help'], None),
    }


def _tree(path):
    path = Path(path)
    if path.is_file():
        return path.read_bytes()
    return {str(p.relative_to(path)): p.read_bytes() for p in sorted(path.rglob('*'))
            if p.is_file()}


@pytest.fixture
def good_cli(corpus_files, tmp_path_factory, capsys):
    """``(key, reference)`` of a case's command and a function that runs its good invocation
    and returns (exit status, stdout, output files); the reference is taken the first time."""
    import shutil

    from graspq_core.cli import main
    out = corpus_files['good_out']
    goods = _good_cli(corpus_files, out)

    def answer(key):
        argv, output = goods[key]
        if output is not None and output.exists():
            shutil.rmtree(output) if output.is_dir() else output.unlink()
        capsys.readouterr()
        status = main(argv)
        # everything but the wall time a command reports
        printed = re.sub(r'\b\d+(\.\d+)? s\b', '<seconds> s', capsys.readouterr().out)
        return status, printed, _tree(output) if output is not None else None

    def reference(argv):
        key = ' '.join(argv[:2]) if ' '.join(argv[:2]) in goods else argv[0]
        if key not in corpus_files['references']:
            corpus_files['references'][key] = answer(key)
            assert corpus_files['references'][key][0] == 0, (key, corpus_files['references'][key])
        return key, corpus_files['references'][key]
    return reference, answer


@pytest.fixture(scope='module')
def corpus_files(tmp_path_factory):
    import fixtures
    root = tmp_path_factory.mktemp('cli_corpus')
    files = fixtures.build(root / 'in', root / 'out')
    from graspq_core.learning.persistence import default_model_path
    files['default_model'] = str(default_model_path())
    from graspq_core.cli import main
    files['good_tries'] = root / 'good_tries.csv'
    assert main(['bag', 'export', str(fixtures.SAMPLE_BAG), '--out', str(files['good_tries'])]) == 0
    files['good_out'] = root / 'good'
    files['good_out'].mkdir()
    files['references'] = {}
    return files


# --- bags through the replayer node ---------------------------------------------------------------

@pytest.mark.ros
@pytest.mark.parametrize('case_id', case_ids('replayer'))
def test_bad_bag_for_the_replayer(corpus_files, case_id, ros_env, tmp_path):
    c = substitute(case('replayer', case_id), corpus_files)
    out = subprocess.run([graspq_exe(), 'run', 'graspq_nodes', 'bag_replayer', '--ros-args',
                          '-p', f'bag:={c["bag"]}'], capture_output=True, text=True, timeout=60,
                         env=ros_env)
    lines = [line for line in out.stderr.splitlines()
             if line.strip() and not line.startswith('pybullet build time')]
    assert out.returncode == 2, out.stderr
    assert len(lines) == 1, out.stderr
    one_clear_line(lines[0])
    assert re.search(c['expect'], lines[0]), lines[0]
    assert os.path.isdir(os.path.dirname(c['bag']))
    # and the replayer plays a good bag through: every recorded try, on a topic of its own (so
    # that no suite on this domain receives them)
    from graspq_core.bags import bag_info
    sample = corpus_files['sample_bag']
    n = bag_info(str(sample))['topics']['/graspq/experiments']['count']
    good = subprocess.run([graspq_exe(), 'run', 'graspq_nodes', 'bag_replayer', '--ros-args',
                           '-p', f'bag:={sample}', '-p', 'rate:=100.0', '-p', 'start_delay:=0.0',
                           '-p', "topics:=['/graspq/experiments']",
                           '-p', 'wait_for_subscribers:=0.0',
                           '-r', '/graspq/experiments:=/corpus_replay/experiments'],
                          capture_output=True, text=True, timeout=60, env=ros_env)
    assert good.returncode == 0, good.stderr
    assert f'played {n} messages from {sample}' in good.stdout + good.stderr, good.stderr


def counts():
    return {kind: len(load(kind)) for kind in KINDS}


if __name__ == '__main__':
    n = counts()
    print(', '.join(f'{k} {v}' for k, v in n.items()) + f'; {sum(n.values())} cases')
