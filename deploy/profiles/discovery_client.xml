<?xml version="1.0" encoding="UTF-8" ?>
<!-- coflow with a Fast DDS discovery server (no multicast at all), for onboard computers
     on a network where multicast is unwanted or unavailable. Start the server on one
     computer, bound to the onboard LAN address only:
       fastdds discovery -i 0 -l 10.42.0.1 -p 11811
     then every process: --profile-file deploy/profiles/discovery_client.xml --profile coflow_discovery_client
     Change both addresses below to the server's and this computer's LAN address. -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>coflow_udp_lan</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.42.0.2</address>  <!-- this computer's address on the onboard LAN -->
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="coflow_discovery_client">
      <rtps>
        <name>coflow</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>coflow_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
