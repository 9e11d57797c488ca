"""The shipped RViz config and Foxglove layout parse and show the suite's names (RViz and
Foxglove themselves are not installable here: README "Seeing the ranking")."""

import json
import os

import yaml

CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'config')
SHOWN = {'/graspq/ranked_grasps/markers', '/graspq/object_pose', '/robot_description'}


def test_the_rviz_config_shows_grasps_object_robot_and_tf_in_world():
    from graspq_nodes import names
    with open(os.path.join(CONFIG, 'graspq.rviz')) as f:
        config = yaml.safe_load(f)
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == 'world'
    displays = {d['Class']: d for d in manager['Displays']}
    assert {'rviz_default_plugins/TF', 'rviz_default_plugins/RobotModel',
            'rviz_default_plugins/MarkerArray', 'rviz_default_plugins/Grid'} <= set(displays)
    topics = {d['Topic']['Value'] for d in manager['Displays'] if 'Topic' in d}
    topics.add(displays['rviz_default_plugins/RobotModel']['Description Topic']['Value'])
    assert topics == SHOWN
    assert f'/graspq/{names.MARKERS}' in topics and f'/graspq/{names.OBJECT_POSE}' in topics
    # the latched description needs a transient local subscriber
    assert displays['rviz_default_plugins/RobotModel']['Description Topic'][
        'Durability Policy'] == 'Transient Local'


def test_the_foxglove_layout_references_its_panels_and_the_same_topics():
    with open(os.path.join(CONFIG, 'graspq.foxglove.json')) as f:
        layout = json.load(f)

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node['first']) + \
            leaves(node['second'])

    assert sorted(leaves(layout['layout'])) == sorted(layout['configById'])
    scene = layout['configById']['3D!graspq']
    assert scene['followTf'] == 'world'
    urdf = [layer for layer in scene['layers'].values() if layer['layerId'] == 'foxglove.Urdf']
    assert set(scene['topics']) | {urdf[0]['topic']} == SHOWN
