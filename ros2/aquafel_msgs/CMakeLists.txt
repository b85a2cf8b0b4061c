# A ROS 2 package (colcon build in a ROS 2 workspace), not part of the aquafel build: the
# message definitions ROS 2 needs to decode the fleet's echoable topics.
cmake_minimum_required(VERSION 3.8)
project(aquafel_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/Sample.msg
  msg/Mission.msg
  msg/Command.msg
  msg/ZonePlan.msg)
ament_package()
