<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fuzzymotion as a secured client of a Discovery Server (docs/deploy.md): no
  multicast at all. Every participant announces itself to the server at
  $FZM_DISCOVERY_SERVER, port $FZM_DISCOVERY_PORT (default 11811; server id
  0, as `fastdds discovery -i 0` starts it), and to a backup server (id 1)
  at $FZM_DISCOVERY_BACKUP (default: the same address), port
  $FZM_DISCOVERY_BACKUP_PORT (default 11812), if one runs. Data goes peer to
  peer over UDPv4 on the interface whose address is in $FZM_DDS_ADDRESS; no
  shared memory. Select it per process with the profile option of every
  fzm program, or `profile:` in a deployment file.

  With DDS Security on top (docs/deploy.md, "DDS Security"): the same
  plugins and files as secure.xml, from $FZM_SECURITY_DIR and
  $FZM_IDENTITY.

  NOT WORKING with Debian's Fast DDS 2.9.1, as tried here (docs/deploy.md,
  "Discovery Server and security"): with `fastdds discovery` unsecured, no
  secured client matched another in 20 s and each aborted at exit on an
  assertion in SecurityManager::encode_rtps_message; a secured server
  (`fastdds discovery -x` with the same properties) takes the GUID prefix
  PKI-DH derives from its certificate, not the one listed below, and
  aborted on the same assertion. Use secure.xml (multicast discovery).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fzm_secure_ds_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>${FZM_DDS_ADDRESS}</address>
          <!-- Peers on the same host: Fast DDS sends to a local address
               through loopback, so loopback must be allowed too. -->
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fzm_secure_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>fzm_secure_ds_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>${FZM_DISCOVERY_SERVER}</address>
                      <port>${FZM_DISCOVERY_PORT:-11811}</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
              <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>${FZM_DISCOVERY_BACKUP:-${FZM_DISCOVERY_SERVER}}</address>
                      <port>${FZM_DISCOVERY_BACKUP_PORT:-11812}</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- How often a client pings a server it has not heard from. -->
            <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <!-- 30 s as in secure.xml (docs/deploy.md, "Leases under DDS Security"). -->
            <leaseDuration><sec>30</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://${FZM_SECURITY_DIR}/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://${FZM_SECURITY_DIR}/identities/${FZM_IDENTITY}/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://${FZM_SECURITY_DIR}/identities/${FZM_IDENTITY}/key.pem</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://${FZM_SECURITY_DIR}/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://${FZM_SECURITY_DIR}/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://${FZM_SECURITY_DIR}/identities/${FZM_IDENTITY}/permissions.p7s</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
