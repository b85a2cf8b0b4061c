# A ROS 2 package (colcon build in a ROS 2 workspace), not part of the aquafel build: the
# message definitions ROS 2 needs to decode the fleet's topics. The .msg ones are key-less under
# ROS 2 names (any ROS 2 echoes them); the .idl ones are keyed (@key), as the fleet writes them:
# a ROS 2 whose rmw_fastrtps supports keyed topics (docs.ros.org "Topic Keys") echoes them, an
# older one lists them only.
cmake_minimum_required(VERSION 3.8)
project(aquafel_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/Sample.msg
  msg/Mission.msg
  msg/Command.msg
  msg/ZonePlan.msg
  msg/Point.idl
  msg/ModelLayerGrid.idl
  msg/Counter.idl
  msg/VehicleState.idl
  msg/Guidance.idl
  msg/FitReport.idl
  msg/ModelGrid.idl
  msg/Status.idl
  msg/Waypoint.idl
  msg/Hello.idl
  msg/Welcome.idl
  msg/Heartbeat.idl
  msg/Bye.idl
  msg/SampleAck.idl
  msg/ExplorationData.idl)
ament_package()
