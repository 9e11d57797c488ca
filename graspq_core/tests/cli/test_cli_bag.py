import argparse
import json

import pytest

from graspq_core.bags.sample import write_sample_bag
from graspq_core.cli import COMMAND_MODULES, bag
from graspq_core.datasets_io import read_tries_csv


def _run(argv):
    # only the bag group: the full parser imports every group, some still being written
    parser = argparse.ArgumentParser(prog='graspq')
    bag.register(parser.add_subparsers(dest='command'))
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('cli') / 'b'
    return path, write_sample_bag(path, n_tries=4, streams=False)


def test_registered():
    assert 'graspq_core.cli.bag' in COMMAND_MODULES


def test_info_json_prints_only_json(small_bag, capsys):
    path, records = small_bag
    assert _run(['bag', 'info', str(path), '--json']) == 0
    info = json.loads(capsys.readouterr().out)
    assert info['tries'] == len(records) and info['version'] == 9


def test_info_text_lists_topics(small_bag, capsys):
    path, _ = small_bag
    assert _run(['bag', 'info', str(path)]) == 0
    out = capsys.readouterr().out
    assert 'Topic: /graspq/experiments | Type: graspq_msgs/msg/ExperimentalGrasp | Count: 4' in out


def test_export_writes_the_try_table(small_bag, tmp_path):
    path, records = small_bag
    assert _run(['bag', 'export', str(path), '--out', str(tmp_path / 't.csv')]) == 0
    rows = read_tries_csv(tmp_path / 't.csv')
    assert [r['try_id'] for r in rows] == [r.try_id for r in records]
    assert [r['score'] for r in rows] == [r.score for r in records]
    # sample tries 0..2 share a candidate: SUCCESS, FAIL, UNKNOWN -> Fragile
    assert rows[0]['group_label'] == 'FRAGILE'
