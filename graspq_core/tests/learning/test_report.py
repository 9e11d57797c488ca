import json
import os

from graspq_core.learning import datasets
from graspq_core.learning.report import markdown_table, write_report


def test_markdown_table():
    text = markdown_table(['a', 'b'], [[1, 0.12345], ['x', float('nan')]])
    assert text.splitlines() == ['| a | b |', '|---|---|', '| 1 | 0.123 |', '| x | - |']


def test_write_report_small(syn_table, fitted_predictor, tmp_path):
    out = str(tmp_path / 'rep')
    results = write_report(syn_table, out, model=fitted_predictor, classifiers=('tree', 'knn'),
                           ablation_classifiers=('tree',), grid='none', n_splits=3,
                           progress=False)
    files = set(os.listdir(out))
    assert {'report.md', 'report.json', 'roc.png', 'reliability.png', 'confusion_two_step.png',
            'confusion_direct.png', 'confusion_binary.png', 'hist_QA1.png'} <= files
    text = open(os.path.join(out, 'report.md')).read()
    assert 'SYNTHETIC' not in text  # syn_table is in memory, not from a marked directory
    assert '## Model comparison: success (binary)' in text and '| tree |' in text
    assert json.load(open(os.path.join(out, 'report.json')))['split'] == 'objects'
    assert len(results['ablation'][0]) == 1 + len(datasets.SIGNALS)  # classifier + signals
    assert [r['classifier'] for r in results['comparison']['three']] == ['tree', 'knn']
