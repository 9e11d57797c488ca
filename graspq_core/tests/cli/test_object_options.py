"""Every command that takes an object takes a user mesh with ``--mass`` / ``--density`` the same
way (``graspq_core.cli.object_options``), and the values reach the loading of the mesh."""

import json

import pytest
import trimesh

from graspq_core.cli import main
from graspq_core.objects import library


class Reached(Exception):
    """Raised where the mesh is made into an object: the command got that far."""


@pytest.fixture(scope='module')
def mesh(tmp_path_factory):
    path = tmp_path_factory.mktemp('mesh') / 'carton.obj'
    trimesh.creation.box((0.06, 0.05, 0.10)).export(path)
    return str(path)


def _commands(mesh, out):
    return {
        'objects show': ['objects', 'show', mesh],
        'generate': ['generate', '--object', mesh, '--hand', 'barrett', '--max', '5',
                     '--out', str(out / 'gen')],
        'render': ['render', '--object', mesh, '--hand', 'barrett', '--candidate', 'x',
                   '--out', str(out / 'r.png')],
        'rank': ['rank', '--object', mesh, '--hand', 'barrett'],
        'execute': ['execute', '--object', mesh, '--hand', 'barrett', '--bag', str(out / 'b')],
        'campaign': ['campaign', '--objects', mesh, '--hands', 'barrett', '--out',
                     str(out / 'c')],
        'tables build': ['tables', 'build', '--object', mesh, '--hand', 'barrett'],
        'analyze sensitivity': ['analyze', 'sensitivity', '--object', mesh, '--hand', 'barrett',
                                '--out', str(out / 's')],
        'hands benchmark': ['hands', 'benchmark', '--hands', 'barrett', '--objects', mesh,
                            '--out', str(out / 'h')],
    }


@pytest.mark.parametrize('command', ['objects show', 'generate', 'render', 'rank', 'execute',
                                     'campaign', 'tables build', 'analyze sensitivity',
                                     'hands benchmark'])
@pytest.mark.parametrize('option', [('--mass', 0.15), ('--density', 600.0)])
def test_the_mass_or_density_reaches_the_loading_of_a_user_mesh(command, option, mesh, tmp_path,
                                                                 monkeypatch):
    seen = {}

    def make_object(mesh, mass=None, density=None, **kw):
        seen.update(mass=mass, density=density)
        raise Reached

    monkeypatch.setattr(library, 'make_object', make_object)
    argv = _commands(mesh, tmp_path)[command] + [option[0], str(option[1])]
    with pytest.raises(Reached):
        main(argv)
    assert seen[option[0][2:]] == option[1]


@pytest.mark.parametrize('command', ['rank', 'generate', 'campaign', 'tables build'])
def test_a_user_mesh_without_a_mass_is_refused_in_one_line(command, mesh, tmp_path, capsys):
    assert main(_commands(mesh, tmp_path)[command]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'mass' in err[0]


@pytest.mark.parametrize('extra, says', [(['--mass', '-1'], '--mass must be a positive'),
                                         (['--density', 'nan'], '--density must be a positive'),
                                         (['--mass', '0.1', '--density', '500'], 'not both')])
def test_bad_masses_are_refused_in_one_line(extra, says, mesh, capsys):
    assert main(['rank', '--object', mesh, '--hand', 'barrett'] + extra) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0]


def test_graspq_rank_ranks_a_user_mesh_given_its_mass(mesh, capsys):
    assert main(['rank', '--object', mesh, '--mass', '0.15', '--hand', 'barrett',
                 '--candidates', '60', '--top', '3', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['context']['object_mass'] == pytest.approx(0.15)
    assert out['n_candidates'] > 0
