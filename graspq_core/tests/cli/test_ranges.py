"""A numeric setting outside its range is refused where the command line is parsed: exit 2 and
one line naming the argument, before any work (``graspq_core.cli.ranges``)."""

import re

import pytest

from graspq_core.cli import main
from graspq_core.cli.ranges import CONE_EDGES, FRICTION, SEED, integer, real

BAD = [
    (['generate', '--object', 'box', '--hand', 'barrett', '--seed', '-1'], '--seed'),
    (['generate', '--object', 'box', '--hand', 'barrett', '--seed', str(2 ** 32)], '--seed'),
    (['generate', '--object', 'box', '--hand', 'barrett', '--max', '0'], '--max'),
    (['relabel', 'some.mcap', '--out', 'x', '--cone-edges', '2'], '--cone-edges'),
    (['relabel', 'some.mcap', '--out', 'x', '--cone-edges', '100000'], '--cone-edges'),
    (['relabel', 'some.mcap', '--out', 'x', '--friction', '1e6'], '--friction'),
    (['relabel', 'some.mcap', '--out', 'x', '--friction', '0'], '--friction'),
    (['relabel', 'some.mcap', '--out', 'x', '--friction', 'nan'], '--friction'),
    (['rank', '--object', 'box', '--hand', 'barrett', '--min-success', '1.5'], '--min-success'),
    (['rank', '--object', 'box', '--hand', 'barrett', '--top', 'three'], '--top'),
    (['train', '--data', 'd', '--out', 'm', '--test-size', '1'], '--test-size'),
    (['thresholds', 'derive', 't.csv', '--low', '-5'], '--low'),
    (['up', '--grace', '-1'], '--grace'),
]


@pytest.mark.parametrize('argv, argument', BAD, ids=[' '.join(a[:1] + a[-2:]) for a, _ in BAD])
def test_an_out_of_range_setting_is_one_line_and_exit_2(argv, argument, capsys):
    assert main(argv) == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(lines) == 1, lines
    assert re.match(rf'graspq [a-z ]+: error: argument {argument}\b', lines[0]), lines[0]
    assert 'Traceback' not in lines[0]


def test_help_still_exits_0(capsys):
    assert main(['generate', '--help']) == 0
    assert '--seed' in capsys.readouterr().out


def test_the_ranges_take_their_ends_as_documented():
    assert SEED('0') == 0 and SEED(str(2 ** 32 - 1)) == 2 ** 32 - 1
    assert CONE_EDGES('3') == 3 and CONE_EDGES('32') == 32
    assert FRICTION('10') == 10.0 and FRICTION('1e-3') == 1e-3
    assert real(0.0, 1.0, low_open=True, high_open=True)('0.5') == 0.5
    assert integer(0)('12') == 12
    for parse, text in ((FRICTION, '0'), (FRICTION, 'inf'), (CONE_EDGES, '33'), (SEED, '1.5'),
                        (real(0.0, 1.0, high_open=True), '1')):
        with pytest.raises(Exception, match='must be'):
            parse(text)
