<?xml version="1.0" encoding="UTF-8"?>
<!-- A ROS 2 node (rmw_fastrtps) on the fleet's host, as the fleet's localhost transport: UDPv4
     on 127.0.0.1 only, unicast discovery to 127.0.0.1 (participant ids 0-31), no multicast and
     no shared memory (the fleet's participants have none). Use it with
       export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/ros2/fastdds-localhost.xml
     (tests/integration/dds_ros2_test.cpp discovers the fleet with this file). For a fleet on
     other hosts (transport udp) list their addresses as initial peers instead. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>aquafel_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="aquafel_localhost" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>aquafel_localhost</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
