import filecmp
from pathlib import Path

import numpy as np
import pytest

from graspq_core.bags import msgtypes as tsmod
from graspq_core.errors import InputError

REPO_MSG = Path(__file__).resolve().parents[3] / 'graspq_msgs' / 'msg'


def test_shipped_msg_copy_equals_repository():
    originals = sorted(p.name for p in REPO_MSG.glob('*.msg'))
    copies = sorted(p.name for p in tsmod.DATA_MSG_DIR.glob('*.msg'))
    hint = 'copy them: cp graspq_msgs/msg/*.msg graspq_core/src/graspq_core/data/msg/'
    assert originals and originals == copies, hint
    match, mismatch, errors = filecmp.cmpfiles(REPO_MSG, tsmod.DATA_MSG_DIR, originals,
                                               shallow=False)
    assert not mismatch and not errors, f'{mismatch} differ; {hint}'


def test_msg_dir_prefers_repository_and_env(monkeypatch, tmp_path):
    monkeypatch.delenv('GRASPQ_MSG_DIR', raising=False)
    assert tsmod.msg_dir() == REPO_MSG
    monkeypatch.setenv('GRASPQ_MSG_DIR', str(tmp_path))
    with pytest.raises(InputError):
        tsmod.msg_dir()


def test_typestore_registers_every_graspq_message():
    store = tsmod.typestore()
    names = {f'graspq_msgs/msg/{p.stem}' for p in REPO_MSG.glob('*.msg')}
    assert names <= set(store.types)
    _, fields = store.fielddefs['graspq_msgs/msg/ExperimentalGrasp']
    assert [f for f, _ in fields][:2] == ['header', 'try_id']
    assert store.hash_rihs01('graspq_msgs/msg/ExperimentalGrasp').startswith('RIHS01_')


def test_typestore_from_shipped_copy_matches_repository_hashes():
    repo, shipped = tsmod.typestore(REPO_MSG), tsmod.typestore(tsmod.DATA_MSG_DIR)
    for name in ('graspq_msgs/msg/ExperimentalGrasp', 'graspq_msgs/msg/RankedGrasp'):
        assert repo.hash_rihs01(name) == shipped.hash_rihs01(name)


def test_make_message_fills_defaults_and_rejects_unknown_fields():
    store = tsmod.typestore()
    msg = tsmod.make_message(store, 'sensor_msgs/msg/JointState',
                             {'name': ['a'], 'position': [1.5]})
    assert msg.name == ['a'] and msg.position.dtype == np.float64 and msg.position[0] == 1.5
    assert msg.velocity.shape == (0,) and msg.header.frame_id == ''
    with pytest.raises(InputError, match='no field'):
        tsmod.make_message(store, 'sensor_msgs/msg/JointState', {'nam': []})
    with pytest.raises(InputError, match='unknown message type'):
        tsmod.make_message(store, 'nope_msgs/msg/X', {})
