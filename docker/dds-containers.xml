<?xml version="1.0" encoding="UTF-8" ?>
<!-- DDS transport profile for containers (docker/compose.yaml) and for the runner's namespace run
     of the same topology (aquafel-run --isolate --dds-profile docker/dds-containers.xml):
     - UDPv4 only: no shared memory across containers, no built-in transports;
     - no multicast: one unicast metatraffic locator (any address, port 7400 + 250 * domain...
       computed by Fast DDS from the domain as usual) and unicast initial peers: the first 39
       addresses of the user network 172.28.0.0/24, where Docker (and the runner) place the
       containers (.2 = first service), 2 participant ids per host (one role per container);
     - datagrams of at most 1400 bytes (RTPS fragments are repaired one by one on lossy radio
       links) and 4 MB socket buffers (bursts of model-grid fragments). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>aquafel-udp</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>1400</maxMessageSize>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>2</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="aquafel-container">
      <rtps>
        <userTransports>
          <transport_id>aquafel-udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
          <locator><udpv4><address>172.28.0.2</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.3</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.4</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.5</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.6</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.7</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.8</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.9</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.10</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.11</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.12</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.13</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.14</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.15</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.16</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.17</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.18</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.19</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.20</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.21</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.22</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.23</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.24</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.25</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.26</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.27</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.28</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.29</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.30</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.31</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.32</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.33</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.34</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.35</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.36</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.37</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.38</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.39</address></udpv4></locator>
          <locator><udpv4><address>172.28.0.40</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
