<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fuzzymotion across hosts on one LAN, with DDS's own multicast discovery
  (docs/deploy.md). UDPv4 on one interface only, the one whose address is in
  $FZM_DDS_ADDRESS; no shared memory (processes in separate network
  namespaces or hosts would otherwise reach each other through /dev/shm on
  the same machine, or fail to on different ones). Select it per process
  with the profile option of every fzm program, or `profile:` in a
  deployment file. The $VARs are filled from the environment by
  fuzzymotion's participant factory (Fast DDS 2.9 itself does not).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fzm_lan_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>${FZM_DDS_ADDRESS}</address>
          <!-- Peers on the same host: Fast DDS sends to a local address
               through loopback, so loopback must be allowed too. -->
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fzm_lan" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>fzm_lan_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A crashed peer is forgotten within seconds, as on loopback. -->
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
