import math

import numpy as np
import pytest

from bag_helpers import assert_records_equal
from graspq_core.bags import from_message, to_dict, to_message, typestore
from graspq_core.bags.sample import sample_try
from graspq_core.errors import InputError
from graspq_core.types import Contact


def test_message_round_trip_through_cdr():
    store = typestore()
    for i in range(3):
        record = sample_try(i, seed=3)
        raw = store.serialize_cdr(to_message(record, store), 'graspq_msgs/msg/ExperimentalGrasp')
        back = from_message(store.deserialize_cdr(raw, 'graspq_msgs/msg/ExperimentalGrasp'))
        assert_records_equal(record, back)


def test_dict_uses_joint_names_enums_and_nan():
    record = sample_try(0)
    d = to_dict(record)
    assert d['contacts'][0]['joints'] == [record.joint_names[j] for j in record.contacts[0].joints]
    assert d['score']['value'] == 1 and d['last_step']['value'] == 10
    assert math.isnan(d['metrics']['qb3']) and d['metrics']['normalization_id'] == 'thesis'
    assert d['header']['stamp'] == {'sec': 15, 'nanosec': 0}
    assert d['hand_pose']['header']['frame_id'] == 'world'


def test_contact_joints_without_names_survive_as_indices():
    record = sample_try(1)
    record.joint_names, record.joint_positions = (), None
    record.contacts = [Contact(np.zeros(3), np.array([0, 0, 1.0]), 'l', (0, 3))]
    back = from_message(to_message(record))
    assert back.contacts[0].joints == (0, 3) and back.joint_positions is None


@pytest.mark.parametrize('field, value', [('score', 'GREAT'), ('last_step', 'FLY'),
                                          ('try_index', -1), ('stamp', math.nan),
                                          ('gravity', np.zeros(2))])
def test_bad_records_raise_input_error(field, value):
    record = sample_try(0)
    setattr(record, field, value)
    with pytest.raises(InputError):
        to_dict(record)
