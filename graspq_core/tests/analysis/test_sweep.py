"""Design sweep: variants generated as models, evaluated, the best chosen (thesis 6.5)."""

import xml.etree.ElementTree as ET

import pandas as pd
import pytest

from graspq_core.analysis.sweep import best_design, design_grid, run_sweep, write_sweep_report
from graspq_core.errors import InputError
from graspq_core.hands import load_hand


def test_two_values_of_one_parameter_give_two_evaluated_models(tmp_path, tiny_model):
    grid = [('proximal_length', [0.06, 0.09])]
    designs, result, best = run_sweep('sah', grid, ['jar'], tmp_path, candidates=16, jobs=1,
                                      model=tiny_model, progress=False)
    assert len(designs) == 2
    assert list(designs['proximal_length']) == [0.06, 0.09]
    lengths = []
    for name in designs.index:
        hand = load_hand(str(tmp_path / 'variants' / name))
        assert hand.name == name
        origin = ET.parse(hand.urdf_path).getroot().find(
            "joint[@name='index_med_joint']/origin").get('xyz')
        lengths.append(float(origin.split()[0]))
        assert (tmp_path / 'tables' / name / 'jar' / 'candidates.csv').is_file()
        assert designs.loc[name, 'candidates'] > 0
    assert lengths == pytest.approx([0.06, 0.09])
    assert best in designs.index and designs.loc[best, 'best']
    summary = write_sweep_report(designs, result, best, grid, tmp_path / 'report', 'sah')
    assert summary['best'] == best
    assert (tmp_path / 'report' / 'sweep.png').stat().st_size > 0
    assert 'Best design' in (tmp_path / 'report' / 'report.md').read_text()


def test_best_design_prefers_robust_then_feasible():
    table = pd.DataFrame({'robust': [0.641, 0.645, 0.60], 'with_contact': [1990, 2008, 3000]},
                         index=['a', 'b', 'c'])
    assert best_design(table) == 'b'                     # tie at 0.64: more grasps wins
    table.loc['a', 'with_contact'] = 2100
    assert best_design(table) == 'a'
    assert best_design(table, decimals=None) == 'b'
    with pytest.raises(InputError):
        best_design(pd.DataFrame({'robust': [float('nan')], 'with_contact': [0]}))


def test_design_grid_is_the_cartesian_product():
    grid = design_grid([('a', [0, 15]), ('b', [1, 2, 3])])
    assert len(grid) == 6 and grid[1] == {'a': 0, 'b': 2}
    with pytest.raises(InputError):
        design_grid([('a', [0]), ('a', [1])])


def test_cli_sweep_json_and_errors(tmp_path, tiny_model, capsys):
    import json

    from graspq_core.cli import main
    base = ['hands', 'sweep', '--hand', 'sah', '--objects', 'jar', '--out', str(tmp_path),
            '--candidates', '6', '--jobs', '1', '--model', tiny_model]
    assert main(base + ['--param', 'finger_spacing=0.04', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['best'] == 'sah+finger_spacing=0.04'
    assert doc['best_values'] == {'finger_spacing': 0.04}
    assert len(doc['designs']) == 1 and doc['designs'][0]['best'] is True
    assert main(base + ['--param', 'wingspan=1:2:1']) == 2
    assert 'no design parameter' in capsys.readouterr().err
