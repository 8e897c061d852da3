<?xml version="1.0" encoding="UTF-8" ?>
<!-- nlgraph's ROS 2 runs (nlgraph/ros/launch.py, ros_environment): Fast DDS on the loopback
     interface, over UDP only. ROS's own LOCALHOST discovery range adds a shared-memory transport,
     and a node that dies without closing (a crash; the fault tests' kill) leaves its shared-memory
     port behind: writers still matched to it can stall (the sim's /clock among them), and /dev/shm
     keeps its files for ever. Set FASTDDS_DEFAULT_PROFILES_FILE or ROS_AUTOMATIC_DISCOVERY_RANGE
     to use your own configuration instead. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <!-- participants one host can discover (ROS's LOCALHOST range uses the same) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="nlgraph_loopback" is_default_profile="true">
      <rtps>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>loopback_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
