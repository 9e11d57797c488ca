"""Launch the graspq node suite on a full ROS 2 Jazzy install (on pip-wheel machines: graspq up).

    ros2 launch graspq_nodes graspq.launch.py                      # in /graspq
    ros2 launch graspq_nodes graspq.launch.py namespace:=/other    # a second suite beside it
    ros2 launch graspq_nodes graspq.launch.py backend:=ros         # the executor drives sim_driver
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import LaunchConfigurationEquals
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

NODES = ('object_tracker', 'candidate_generator', 'metric_evaluator', 'success_predictor',
         'grasp_ranker')


def generate_launch_description():
    params = os.path.join(get_package_share_directory('graspq_nodes'), 'config', 'graspq.yaml')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='/graspq',
                              description='namespace of every node (topics and services are '
                                          'relative to it)'),
        DeclareLaunchArgument('backend', default_value='sim', choices=['sim', 'ros'],
                              description="the executor's robot: 'sim' (simulated in the "
                                          "executor) or 'ros' (sim_driver behind controller "
                                          'topics; for a real robot, start the executor alone '
                                          'with its parameters, docs/real-robot.md)'),
        *(Node(package='graspq_nodes', executable=name, name=name, namespace=namespace,
               parameters=[params], output='screen', sigterm_timeout='10')
          for name in NODES),
        Node(package='graspq_nodes', executable='grasp_executor', name='grasp_executor',
             namespace=namespace, output='screen', sigterm_timeout='10',
             parameters=[params], condition=LaunchConfigurationEquals('backend', 'sim')),
        Node(package='graspq_nodes', executable='grasp_executor', name='grasp_executor',
             namespace=namespace, output='screen', sigterm_timeout='10',
             parameters=[params, {'backend': 'ros', 'place_service': 'sim_driver/place_object'}],
             condition=LaunchConfigurationEquals('backend', 'ros')),
        Node(package='graspq_nodes', executable='sim_driver', name='sim_driver',
             namespace=namespace, parameters=[params], output='screen', sigterm_timeout='10',
             condition=LaunchConfigurationEquals('backend', 'ros'))])
