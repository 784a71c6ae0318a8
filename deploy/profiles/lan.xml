<?xml version="1.0" encoding="UTF-8" ?>
<!-- coflow on a LAN of onboard computers: UDPv4 with multicast discovery, restricted to
     the interfaces listed below. Chosen only on purpose:
       coflow_agent ... --profile-file deploy/profiles/lan.xml --profile coflow_lan
     Edit the whitelist to the onboard network's address (never leave it empty, which
     would use every interface). -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>coflow_udp_lan</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.42.0.1</address>  <!-- this computer's address on the onboard LAN -->
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>coflow_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="coflow_lan">
      <rtps>
        <name>coflow</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>coflow_shm</transport_id>
          <transport_id>coflow_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
