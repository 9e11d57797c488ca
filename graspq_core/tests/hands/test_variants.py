"""Hand variants for design sweeps: parameters edit the URDF / YAML, variants load as hands."""

import xml.etree.ElementTree as ET

import pytest

from graspq_core.errors import InputError
from graspq_core.hands import load_hand
from graspq_core.hands.variants import make_variant, parse_range


def _origin(path, joint):
    root = ET.parse(path).getroot()
    return [float(v) for v in root.find(f"joint[@name='{joint}']/origin").get('xyz').split()]


def test_variant_edits_the_link_length_everywhere(tmp_path):
    base = load_hand('sah')
    folder = make_variant(base, {'proximal_length': 0.09}, tmp_path)
    hand = load_hand(folder)
    assert hand.name == 'sah+proximal_length=0.09'
    assert hand.description['variant_of'] == 'sah'
    assert _origin(hand.urdf_path, 'thumb_med_joint')[0] == pytest.approx(0.09)
    assert _origin(base.urdf_path, 'thumb_med_joint')[0] == pytest.approx(0.075)
    box = ET.parse(hand.urdf_path).getroot().find("link[@name='index_prox']/collision")
    assert float(box.find('geometry/box').get('size').split()[0]) == pytest.approx(0.09)
    assert float(box.find('origin').get('xyz').split()[0]) == pytest.approx(0.045)
    # the base constants are kept so all designs of a sweep share the QB2 / QC2 scale
    assert hand.area_max == base.area_max and hand.volume_max == base.volume_max


def test_angle_parameter_is_converted_to_radians(tmp_path):
    hand = load_hand(make_variant('sah', {'thumb_cmc_deg': 30}, tmp_path))
    rpy = {j.name: j.rpy for j in hand.urdf_joints}
    assert rpy['thumb_opp_joint'][2] == pytest.approx(0.5235988, abs=1e-6)


def test_bad_parameters_are_one_line_errors(tmp_path):
    with pytest.raises(InputError, match='no design parameter'):
        make_variant('sah', {'wingspan': 1.0}, tmp_path)
    with pytest.raises(InputError, match='outside its range'):
        make_variant('sah', {'proximal_length': 1.0}, tmp_path)
    with pytest.raises(InputError, match='no design parameter'):
        make_variant('barrett', {'proximal_length': 0.05}, tmp_path)


def test_parse_range_includes_the_stop():
    assert parse_range('thumb_cmc_deg=0:45:15') == ('thumb_cmc_deg', [0.0, 15.0, 30.0, 45.0])
    assert parse_range('a=0.06,0.09') == ('a', [0.06, 0.09])
    for bad in ('a', 'a=1:0:1', 'a=0:1:0', 'a=x:1:1', 'a=1:2'):
        with pytest.raises(InputError):
            parse_range(bad)
