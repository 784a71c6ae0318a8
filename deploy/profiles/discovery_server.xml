<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS discovery server for coflow's onboard computers, bound to the onboard
     LAN address only (started with `-l <address>` alone, the server still binds and
     announces every interface, and clients whitelisted to the LAN cannot reach what it
     announces). On the server's computer:
       fastdds discovery -x deploy/profiles/discovery_server.xml
     Change both addresses below to that computer's LAN address; the clients use
     deploy/profiles/discovery_client.xml. -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>coflow_udp_lan</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.42.0.1</address>  <!-- the server computer's address on the onboard LAN -->
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="coflow_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>coflow_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
