"""Launch the graspq node suite on a full ROS 2 Jazzy install (on pip-wheel machines: graspq up)."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node

NODES = ('object_tracker', 'candidate_generator', 'metric_evaluator', 'success_predictor',
         'grasp_ranker', 'grasp_executor')


def generate_launch_description():
    params = os.path.join(get_package_share_directory('graspq_nodes'), 'config', 'graspq.yaml')
    return LaunchDescription([
        Node(package='graspq_nodes', executable=name, name=name, parameters=[params],
             output='screen')
        for name in NODES])
