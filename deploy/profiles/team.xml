<?xml version="1.0" encoding="UTF-8" ?>
<!-- coflow across a team's onboard computers, as `coflow launch` sends it to each one:
     a template. Before copying it to a computer the launcher puts that computer's
     `address` (team file) where COFLOW_ADDRESS stands and one initial-peer locator per
     computer of the team where COFLOW_PEERS stands, so that one file serves every computer.
     UDPv4 bound to that one address (never every interface), unicast discovery to the
     team's addresses (no multicast: no multicast route is needed on the onboard network),
     no shared memory (it would not cross computers, and processes on one computer talk
     over its address like everyone else). Participant name "coflow_team". -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>coflow_udp_team</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>COFLOW_ADDRESS</address>
        </interfaceWhiteList>
        <!-- several processes per computer, plus tools: room for 32 participants each -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="coflow_team">
      <rtps>
        <name>coflow</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>coflow_udp_team</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>COFLOW_ADDRESS</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            COFLOW_PEERS
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>COFLOW_ADDRESS</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
