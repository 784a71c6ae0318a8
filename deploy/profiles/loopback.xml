<?xml version="1.0" encoding="UTF-8" ?>
<!-- coflow's default DDS profile: everything stays on this host.
     UDPv4 bound to 127.0.0.1 only, for discovery and for user data (tools, other
     vendors' DDS). The SHM transport is registered, but user data does not use it:
     defaultUnicastLocatorList below lists only the UDP locator, so no reader announces an
     SHM one (measured; announcing both would send every sample twice in Fast DDS 2.9.1,
     and SHM alone loses other vendors: docs/benchmarks.md). No multicast at all: discovery is unicast to
     the initial peer 127.0.0.1, which Fast DDS expands to the well-known ports of
     participant ids 0..maxInitialPeersRange. Loaded by coflow by name
     ("coflow_loopback"); never rely on Fast DDS's built-in default, which multicasts
     discovery on every interface. -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>coflow_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>coflow_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- planner + N agents + sim + bridges + tools on one host: room for 64 participants -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <!-- A tick is a burst (N onboard states to N agents, N states to N peers): the
             kernel's default 208 KiB receive buffer overflowed for a team of 11 (1090 datagrams
             dropped in 20 s, each repaired only by the next heartbeat). Capped by
             net.core.rmem_max / wmem_max. -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="coflow_loopback">
      <rtps>
        <name>coflow</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>coflow_shm</transport_id>
          <transport_id>coflow_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A crashed peer is dropped after 2 s, not Fast DDS's default 20 s. -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
