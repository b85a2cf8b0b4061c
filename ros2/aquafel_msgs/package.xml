<?xml version="1.0"?>
<package format="3">
  <name>aquafel_msgs</name>
  <version>0.1.0</version>
  <description>The messages of every aquafel topic (dds: {ros2_names: true}): Sample, Mission,
    Command, ZonePlan (key-less); VehicleState, Guidance, FitReport, ModelGrid, Status, Waypoint,
    Hello, Welcome, Heartbeat, Bye, SampleAck, ExplorationData (keyed, .idl with @key). Field for
    field as idl/*.idl (checked by tests/integration/dds_topics_test.cpp).</description>
  <maintainer email="aquafel@example.org">aquafel</maintainer>
  <license>as the aquafel repository</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
