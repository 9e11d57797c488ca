"""Start-up of the ``graspq`` command: building the parser imports no subcommand's heavy
dependencies (they load when a subcommand runs). How long it takes is a benchmark
(``graspq bench startup``), not a test."""

import json
import subprocess
import sys

from graspq_core import constants

HEAVY = ('sklearn', 'pandas', 'matplotlib', 'pybullet', 'trimesh', 'scipy', 'numpy', 'yaml')


def _imported_after(code):
    out = subprocess.run([sys.executable, '-c', code + '\nimport sys, json\nprint(json.dumps('
                          f'[m for m in {HEAVY!r} if m in sys.modules]))'],
                         capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_building_the_parser_imports_none_of_the_heavy_dependencies():
    assert _imported_after('from graspq_core.cli import build_parser\nbuild_parser()') == []


def test_objects_list_reads_the_shipped_catalogue_without_trimesh():
    code = ('import contextlib, io\nfrom graspq_core.cli import main\n'
            'with contextlib.redirect_stdout(io.StringIO()):\n'
            '    assert main(["objects", "list", "--json"]) == 0')
    assert _imported_after(code) == []


def test_the_names_the_parser_offers_are_the_librarys():
    from graspq_core.learning.splits import SPLITS
    from graspq_core.objects.library import VARIANTS
    assert constants.SPLITS == SPLITS and constants.VARIANTS == VARIANTS


def test_the_shipped_catalogue_is_what_the_library_builds():
    from graspq_core.objects.library import CATALOGUE_PATH, catalogue
    shipped = json.loads(CATALOGUE_PATH.read_text())
    assert json.dumps(shipped) == json.dumps(json.loads(json.dumps(catalogue()))), \
        'regenerate it: graspq_core.objects.library.write_catalogue()'
