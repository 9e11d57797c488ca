"""graspq_core: grasp quality metrics, simulated execution and success prediction.

Pure Python over numpy, scipy, trimesh, pybullet and scikit-learn. Nothing here imports ROS;
the ROS 2 nodes in ``graspq_nodes`` are thin adapters over this package.
"""

__version__ = '0.1.0'
