"""Launch the graspq node suite on a full ROS 2 Jazzy install (on pip-wheel machines: graspq up).

    ros2 launch graspq_nodes graspq.launch.py                      # in /graspq
    ros2 launch graspq_nodes graspq.launch.py namespace:=/other    # a second suite beside it
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

NODES = ('object_tracker', 'candidate_generator', 'metric_evaluator', 'success_predictor',
         'grasp_ranker', 'grasp_executor')


def generate_launch_description():
    params = os.path.join(get_package_share_directory('graspq_nodes'), 'config', 'graspq.yaml')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='/graspq',
                              description='namespace of every node (topics and services are '
                                          'relative to it)'),
        *(Node(package='graspq_nodes', executable=name, name=name, namespace=namespace,
               parameters=[params], output='screen', sigterm_timeout='10')
          for name in NODES)])
