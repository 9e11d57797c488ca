# A subset of control_msgs built by graspq only where the ROS distribution does not provide the
# package (the pip wheels of ROS 2 Jazzy have none): the FollowJointTrajectory action, the
# messages its definition references, and the joint trajectory controller's state. The interface
# files are upstream's, unchanged (README.md), so their RIHS01 type hashes equal Jazzy's.
cmake_minimum_required(VERSION 3.8)
project(control_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(action_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/JointComponentTolerance.msg"
  "msg/JointTolerance.msg"
  "msg/JointTrajectoryControllerState.msg"
  "action/FollowJointTrajectory.action"
  DEPENDENCIES action_msgs builtin_interfaces std_msgs trajectory_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
