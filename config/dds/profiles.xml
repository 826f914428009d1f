<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 participant profiles for dynavoid (DESIGN.md 4a). Select one with
  `--dds-profile NAME` (or DYNAVOID_DDS_PROFILE); this file is found through
  `--dds-profiles FILE`, $FASTRTPS_DEFAULT_PROFILES_FILE, <prefix>/share/dynavoid/dds/,
  or /etc/dynavoid/dds/.

  default   shared memory + UDPv4. The shared-memory segment holds several 848x480
            RgbdFrames (depth 814 KB + colour 1.2 MB each). All dynavoid processes
            on a host run as one user (Fast DDS 2.9 SHM does not cross users).
  loopback  shared memory + UDPv4 on 127.0.0.1 only: nothing leaves the host.
  udp       UDPv4 only (no shared memory): for components on several hosts.
  discovery_client  UDPv4, discovery through a Fast DDS discovery server
            (`fast-discovery-server -i 0 -l 127.0.0.1 -p 11811`; set the address
            below or in DYNAVOID's env file) for networks without multicast.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dynavoid_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <port_queue_capacity>512</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>dynavoid_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>dynavoid_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="default" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>dynavoid_shm</transport_id>
          <transport_id>dynavoid_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="loopback">
      <rtps>
        <userTransports>
          <transport_id>dynavoid_shm</transport_id>
          <transport_id>dynavoid_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="udp">
      <rtps>
        <userTransports>
          <transport_id>dynavoid_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="discovery_client">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>dynavoid_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
