import json
import os

from graspq_core.cli import main


def test_train_score_report(syn_dirs, tmp_path, capsys):
    model = str(tmp_path / 'model')
    assert main(['train', '--data', syn_dirs[0], '--out', model, '--json', '--seed', '2',
                 '--classifier', 'knn', '--grid', 'small']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['synthetic'] is True and doc['split']['how'] == 'objects'
    assert set(doc['split']['test_objects']).isdisjoint(
        json.load(open(os.path.join(model, 'card.json')))['training']['objects'])

    assert main(['score', '--model', model, '--data', syn_dirs[1], '--json']) == 0
    score = json.loads(capsys.readouterr().out)
    assert score['n'] > 0
    for key in ('accuracy', 'f1', 'auc'):
        assert 0 <= score['binary'][key] <= 1
    for key in ('three_class', 'fragile_filter', 'robust_vs_futile'):
        assert 0 <= score[key]['accuracy'] <= 1
    assert score['best_single_metric']['name'] and 0 <= score['best_single_metric']['accuracy'] <= 1

    out = str(tmp_path / 'rep')
    assert main(['report', '--data', syn_dirs[0], '--model', model, '--out', out, '--grid', 'none',
                 '--folds', '3', '--classifiers', 'tree,naive_bayes']) == 0
    text = open(os.path.join(out, 'report.md')).read()
    assert 'SYNTHETIC' in text
    # the report reuses the model's split (seed 2), so no test object was seen in training
    assert 'shares no object with this test split' in text


def test_cli_errors(syn_dirs, tmp_path, capsys):
    assert main(['score', '--model', str(tmp_path / 'nope'), '--data', syn_dirs[0]]) == 2
    err = capsys.readouterr().err
    assert 'graspq score: error:' in err and 'no such model directory' in err
    assert main(['train', '--data', str(tmp_path), '--out', str(tmp_path / 'm')]) == 2
    assert 'no tries.csv' in capsys.readouterr().err
    assert main(['report', '--data', syn_dirs[0], '--out', str(tmp_path / 'r'),
                 '--classifiers', 'forest']) == 2
    assert 'unknown classifier' in capsys.readouterr().err


def test_train_held_out_hand_and_refit(syn_dirs, tmp_path, capsys):
    model = str(tmp_path / 'hand_model')
    assert main(['train', '--data', syn_dirs[0], '--out', model, '--split', 'hand',
                 '--test-hand', 'sdh', '--classifier', 'naive_bayes', '--grid', 'none',
                 '--refit-all', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['split']['test_hands'] == ['sdh']
    card = json.load(open(os.path.join(model, 'card.json')))
    assert card['training']['hands'] == ['barrett', 'sdh']  # refit on all data
    assert card['trained_on'].startswith('all data')
