"""The files the bad-input corpus refers to as ``${name}``: broken hands, meshes, models, bags,
tables and JSON inputs, built at run time (binary garbage is generated, not committed).

``build(inside, outside)`` writes every fixture and returns ``{name: path}``: ``inside`` is a data
folder of the suite under test (the file policy lets the nodes read it), ``outside`` is not.
"""

import gzip
import json
import os
from pathlib import Path
import random
import shutil

ROOT = Path(__file__).resolve().parents[2]
BARRETT = ROOT / 'graspq_core' / 'src' / 'graspq_core' / 'hands' / 'barrett'
SAMPLE_BAG = ROOT / 'bags' / 'sample' / 'box_barrett'
TRIES = ROOT / 'datasets' / 'default_campaign' / 'seed7' / 'tries.csv.gz'


def _garbage(n, seed):
    return random.Random(seed).randbytes(n)


def _hand(folder, yaml_text=None, urdf_bytes=None, yaml_bytes=None):
    folder.mkdir(parents=True, exist_ok=True)
    if yaml_bytes is not None:
        (folder / 'hand.yaml').write_bytes(yaml_bytes)
    else:
        text = (BARRETT / 'hand.yaml').read_text() if yaml_text is None else yaml_text
        (folder / 'hand.yaml').write_text(text)
    if urdf_bytes is None:
        shutil.copy(BARRETT / 'hand.urdf', folder / 'hand.urdf')
    else:
        (folder / 'hand.urdf').write_bytes(urdf_bytes)
    return folder


def _barrett_yaml(replace=None, drop=None):
    lines = (BARRETT / 'hand.yaml').read_text().splitlines()
    out, skipping = [], False
    for line in lines:
        key = line.split(':')[0]
        if skipping and line.startswith((' ', '\t')):
            continue
        skipping = False
        if drop and key == drop:
            skipping = True
            continue
        if replace and key in replace:
            line = f'{key}: {replace[key]}'
            skipping = True  # the block under the replaced key goes too
        out.append(line)
    return '\n'.join(out) + '\n'


def _grasp(**changes):
    doc = {'contacts': [{'point': [0.05, 0, 0], 'normal': [-1, 0, 0]},
                        {'point': [-0.025, 0.0433, 0], 'normal': [0.5, -0.866, 0]},
                        {'point': [-0.025, -0.0433, 0], 'normal': [0.5, 0.866, 0]},
                        {'point': [0, 0, 0.05], 'normal': [0, 0, -1]}],
           'object': {'center': [0, 0, 0], 'distance_max': 0.1}}
    doc.update(changes)
    return doc


def build(inside, outside):
    """The fixtures; ``inside`` may hold those of an earlier build (it is the suite's data
    folder, kept across modules), ``outside`` must be new."""
    inside, outside = Path(inside), Path(outside)
    inside.mkdir(parents=True, exist_ok=True)
    outside.mkdir(parents=True, exist_ok=True)
    f = {}
    # --- hands in a data folder (the policy lets the node read them: the errors are about them)
    f['hand_list'] = _hand(inside / 'hand_list', yaml_text='- barrett\n- sdh\n')
    f['hand_urdf_escape'] = _hand(inside / 'hand_urdf_escape',
                                  _barrett_yaml({'urdf': '../../../../etc/hostname'}))
    f['hand_bad_urdf'] = _hand(inside / 'hand_bad_urdf', urdf_bytes=b'<robot name="x"><joint>')
    f['hand_not_utf8'] = _hand(inside / 'hand_not_utf8', yaml_bytes=b'name: \xff\xfe\n')
    f['hand_palm_string'] = _hand(inside / 'hand_palm_string',
                                  _barrett_yaml({'palm_offset': 'far'}))
    f['hand_no_closing'] = _hand(inside / 'hand_no_closing', _barrett_yaml(drop='closing'))
    f['hand_bad_preshape'] = _hand(inside / 'hand_bad_preshape',
                                   _barrett_yaml({'preshapes': '[{no_such_joint: 1.0}]'}))
    f['hand_nan_palm'] = _hand(inside / 'hand_nan_palm', _barrett_yaml({'palm_offset': '.nan'}))
    (inside / 'mesh_garbage.obj').write_bytes(_garbage(4000, 1))
    f['mesh_garbage'] = inside / 'mesh_garbage.obj'
    (inside / 'mesh_tiny.stl').write_bytes(_garbage(100, 2))
    f['mesh_tiny_stl'] = inside / 'mesh_tiny.stl'
    # --- models in a data folder
    (inside / 'model_empty').mkdir(exist_ok=True)
    f['model_empty'] = inside / 'model_empty'
    (inside / 'model_bad_card').mkdir(exist_ok=True)
    (inside / 'model_bad_card' / 'card.json').write_text('{"format": "something else"}')
    f['model_bad_card'] = inside / 'model_bad_card'
    (inside / 'model_card_not_json').mkdir(exist_ok=True)
    (inside / 'model_card_not_json' / 'card.json').write_bytes(b'\xff{')
    f['model_card_not_json'] = inside / 'model_card_not_json'
    # --- the same kinds of things outside every data folder: refused whether they exist or not
    f['outside_hand'] = _hand(outside / 'hand')
    (outside / 'model').mkdir()
    (outside / 'model' / 'card.json').write_text('{}')
    f['outside_model'] = outside / 'model'
    (outside / 'mesh.obj').write_text('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')
    f['outside_mesh'] = outside / 'mesh.obj'
    f['missing'] = outside / 'no_such_thing'
    link = inside / 'link_to_outside_hand'
    if os.path.lexists(link):   # a second build (the tests in shuffled order) links anew
        link.unlink()
    os.symlink(outside / 'hand', link)
    f['link_outside'] = inside / 'link_to_outside_hand'
    # --- JSON inputs of graspq metrics
    j = outside / 'json'
    j.mkdir()

    def write_json(name, text):
        (j / f'{name}.json').write_text(text) if isinstance(text, str) else \
            (j / f'{name}.json').write_bytes(text)
        f[name] = j / f'{name}.json'

    good = _grasp()
    write_json('json_good', json.dumps(good))
    write_json('json_401_digits',
               json.dumps(good).replace('0.05, 0, 0]', '1' + '0' * 400 + ', 0, 0]', 1))
    write_json('json_5000_digits',
               json.dumps(good).replace('0.05, 0, 0]', '9' * 5000 + ', 0, 0]', 1))
    write_json('json_brackets', '[' * 100_000)
    write_json('json_braces', '{"a":' * 50_000)
    write_json('json_not_utf8', b'\xff\xfe{"contacts": []}')
    write_json('json_string_coord', json.dumps(good).replace('0.05, 0, 0]', '"0.05", 0, 0]', 1))
    write_json('json_bool_coord', json.dumps(good).replace('0.05, 0, 0]', 'true, 0, 0]', 1))
    write_json('json_null_coord', json.dumps(good).replace('0.05, 0, 0]', 'null, 0, 0]', 1))
    write_json('json_cone_edges', json.dumps(_grasp(cone_edges=10 ** 7)))
    write_json('json_cone_256', json.dumps(_grasp(cone_edges=256)))
    write_json('json_friction', json.dumps(_grasp(friction=1e200)))
    write_json('json_friction_string', json.dumps(_grasp(friction='0.4')))
    write_json('json_big_point', json.dumps(good).replace('0.05, 0, 0]', '1e300, 0, 0]', 1))
    write_json('json_nan', json.dumps(good).replace('0.05, 0, 0]', 'NaN, 0, 0]', 1))
    write_json('json_contacts', json.dumps(_grasp(contacts=[good['contacts'][0]] * 100_001)))
    write_json('json_zero_normal', json.dumps(good).replace('[-1, 0, 0]', '[0, 0, 0]', 1))
    write_json('json_string', '"a grasp"')
    write_json('json_distance_huge', json.dumps(_grasp(object={'center': [0, 0, 0],
                                                              'distance_max': 10 ** 401})))
    # --- bags
    b = outside / 'bags'
    b.mkdir()
    (b / 'no_metadata').mkdir()
    shutil.copy(next(SAMPLE_BAG.glob('*.mcap')), b / 'no_metadata')
    f['bag_no_metadata'] = b / 'no_metadata'
    (b / 'empty').mkdir()
    f['bag_empty'] = b / 'empty'
    (b / 'metadata_not_utf8').mkdir()
    (b / 'metadata_not_utf8' / 'metadata.yaml').write_bytes(
        b'rosbag2_bagfile_information:\n  version: \xff\xfe\n')
    f['bag_metadata_not_utf8'] = b / 'metadata_not_utf8'
    (b / 'metadata_list').mkdir()
    (b / 'metadata_list' / 'metadata.yaml').write_text('- 1\n- 2\n')
    f['bag_metadata_list'] = b / 'metadata_list'
    (b / 'escape').mkdir()
    md = (SAMPLE_BAG / 'metadata.yaml').read_text()
    name = next(SAMPLE_BAG.glob('*.mcap')).name
    (b / 'escape' / 'metadata.yaml').write_text(md.replace(f'- {name}', '- ../../../etc/hostname'))
    f['bag_escape'] = b / 'escape'
    (b / 'listed_twice').mkdir()
    shutil.copy(SAMPLE_BAG / name, b / 'listed_twice')
    (b / 'listed_twice' / 'metadata.yaml').write_text(md.replace(f'- {name}',
                                                                 f'- {name}\n  - ./{name}'))
    f['bag_listed_twice'] = b / 'listed_twice'
    os.mkfifo(b / 'a_fifo')
    f['a_fifo'] = b / 'a_fifo'
    (b / 'a_file.csv').write_text('x')
    os.symlink(b / 'a_file.csv', b / 'a_link.csv')
    f['a_link'] = b / 'a_link.csv'
    f['sample_bag'] = SAMPLE_BAG
    os.mkfifo(b / 'fifo_mesh.obj')
    f['fifo_mesh'] = b / 'fifo_mesh.obj'
    (b / 'lists_a_fifo').mkdir()
    shutil.copy(SAMPLE_BAG / 'metadata.yaml', b / 'lists_a_fifo')
    os.mkfifo(b / 'lists_a_fifo' / name)   # the bag's one file is a FIFO: reading it would hang
    f['bag_lists_a_fifo'] = b / 'lists_a_fifo'
    (b / 'garbage.mcap').write_bytes(_garbage(5000, 3))
    f['bag_garbage_mcap'] = b / 'garbage.mcap'
    (b / 'truncated').mkdir()
    for item in SAMPLE_BAG.iterdir():
        data = item.read_bytes()
        (b / 'truncated' / item.name).write_bytes(data if item.name == 'metadata.yaml'
                                                  else data[:len(data) // 3])
    f['bag_truncated'] = b / 'truncated'
    # --- try tables
    t = outside / 'tables'
    t.mkdir()
    text = gzip.decompress(TRIES.read_bytes()).decode()
    (t / 'truncated.csv').write_text(text[:len(text) - 40])
    f['tries_truncated'] = t / 'truncated.csv'
    (t / 'not_utf8.csv').write_bytes(text.encode()[:2000] + b'\xff\xfe\n')
    f['tries_not_utf8'] = t / 'not_utf8.csv'
    (t / 'a_file').write_text('x')
    f['a_file'] = t / 'a_file'
    f['outside'] = outside
    return {k: str(v) for k, v in f.items()}
