<?xml version="1.0" encoding="UTF-8" ?>
<!-- coflow across a team's onboard computers, as `coflow launch` sends it to each one:
     a template. Before copying it to a computer the launcher puts that computer's
     `address` (team file) where COFLOW_ADDRESS stands and one initial-peer locator per
     computer of the team where COFLOW_PEERS stands, and where COFLOW_PEER_RANGE stands how
     many participants an address may have (the busiest address's processes, plus one), so
     that one file serves every computer.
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
        <!-- discovery goes to participant ids 0..range-1 of each address: the busiest
             computer's processes and one more (others announce themselves). 32 here made
             discovery 40 kB/s from every participant to every computer. -->
        <maxInitialPeersRange>COFLOW_PEER_RANGE</maxInitialPeersRange>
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
            <!-- 10 announcements: a lossy link (20 % of packets) loses ten in a row once in
                 10^7, so a participant is not dropped and rediscovered for a few lost
                 packets; a dead process is told by the age of its samples long before. -->
            <leaseDuration><sec>5</sec></leaseDuration>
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
