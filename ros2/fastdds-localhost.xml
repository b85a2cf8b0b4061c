<?xml version="1.0" encoding="UTF-8"?>
<!-- A ROS 2 node (rmw_fastrtps) that watches the fleet from the fleet's host:
     - the fleet's localhost transport: UDPv4 on 127.0.0.1 only, unicast discovery to 127.0.0.1
       (participant ids 0-31), no multicast and no shared memory (the fleet's participants have
       none). For a fleet on other hosts (transport udp) list their addresses as initial peers.
     - its readers in partition "*": a secured fleet writes each identity's topics in its own
       partition (server, zone.K, vehicle.N), an unsecured one in the default partition, named
       "" (which "*" matches too). rmw_fastrtps takes the subscriber's partition from this
       default profile. The node's readers then no longer match plain ROS 2 nodes that write
       in the default partition (an empty list), so use it for the node that watches the fleet.
     Use it with
       export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/ros2/fastdds-localhost.xml
     (tests/integration/dds_ros2_test.cpp reads the fleet with this file). -->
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
    <data_reader profile_name="aquafel_every_partition" is_default_profile="true">
      <qos>
        <partition><names><name>*</name></names></partition>
      </qos>
    </data_reader>
  </profiles>
</dds>
