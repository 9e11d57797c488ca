"""Start-up of the ``graspq`` command: building the parser imports no subcommand's heavy
dependencies (they load when a subcommand runs). How long it takes is a benchmark
(``graspq bench startup``), not a test."""

import json
import math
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
    built = json.loads(json.dumps(catalogue()))
    # names and structure exactly; volumes and masses to 1e-12: a mesh's volume is a sum whose
    # last bit depends on the CPU's vector width (blob_045 differs in the 16th digit between
    # machines of this kind)
    assert _same(shipped, built), \
        'regenerate it: graspq_core.objects.library.write_catalogue()'


def _same(a, b):
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return type(a) is type(b) and a == b
