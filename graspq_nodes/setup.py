from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'graspq_nodes'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        (os.path.join('share', package_name, 'launch'),
         glob(os.path.join('launch', '*launch.[pxy][yma]*'))),
        # parameter files, the RViz config and the Foxglove layout
        (os.path.join('share', package_name, 'config'),
         glob(os.path.join('config', '*.yaml')) + glob(os.path.join('config', '*.rviz'))
         + glob(os.path.join('config', '*.json'))),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='graspq developers',
    maintainer_email='graspq@example.com',
    description='rclpy nodes of graspq over graspq_core',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'object_tracker = graspq_nodes.object_tracker:main',
            'candidate_generator = graspq_nodes.candidate_generator:main',
            'metric_evaluator = graspq_nodes.metric_evaluator:main',
            'success_predictor = graspq_nodes.success_predictor:main',
            'grasp_ranker = graspq_nodes.grasp_ranker:main',
            'grasp_executor = graspq_nodes.grasp_executor:main',
            'bag_replayer = graspq_nodes.bag_replayer:main',
            'sim_driver = graspq_nodes.sim_driver:main',
        ],
    },
)
