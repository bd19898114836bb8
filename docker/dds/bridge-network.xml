<?xml version="1.0" encoding="UTF-8" ?>
<!--
  roverlink DDS profile "bridge-network" (Fast DDS 2.9 XML), for containers on a
  user-defined bridge network (docker/compose.bridge.yaml) or hosts on one LAN.
  Use: the processes' dds-profile option (this file) and dds-profile-name (roverlink).
  (No double hyphens in XML comments, hence no literal flags here.)

  - UDPv4 only. No shared-memory transport: the containers do not share /dev/shm,
    and a SHM locator that the peer cannot open would hide the UDP path.
  - Unicast discovery to the services' static addresses (initial peers), so it works
    where multicast is filtered. maxInitialPeersRange 8: participant ids probed on
    each peer (one process per container; a few spare for restarts/one-shot tools).
  - Same discovery lease as the built-in localhost profile (3 s, announce 0.5 s):
    a peer that disappears without a goodbye is dropped after 3 s.
  Keep the addresses in step with compose.bridge.yaml.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roverlink_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>8</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="roverlink">
      <rtps>
        <name>roverlink</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>roverlink_udpv4</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>172.30.77.10</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>172.30.77.11</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>172.30.77.12</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
