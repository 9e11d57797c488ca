<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>control_msgs</name>
  <!-- the version of the upstream definitions (ros-controls/control_msgs, branch jazzy) -->
  <version>5.8.0</version>
  <description>Part of the control_msgs interfaces of ROS 2 Jazzy (action FollowJointTrajectory, JointTolerance, JointComponentTolerance, JointTrajectoryControllerState), built by graspq where the distribution lacks the package; definitions unchanged from ros-controls/control_msgs.</description>
  <maintainer email="graspq@example.com">graspq developers</maintainer>
  <license>BSD-3-Clause</license>
  <url type="repository">https://github.com/ros-controls/control_msgs/tree/jazzy/control_msgs</url>
  <author email="sglaser@willowgarage.com">Stuart Glaser</author>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>action_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
