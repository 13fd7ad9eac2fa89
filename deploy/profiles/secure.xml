<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fuzzymotion with DDS Security (docs/deploy.md, "DDS Security"): Fast DDS
  2.9's three builtin plugins, PKI-DH authentication, Access-Permissions
  access control and AES-GCM-GMAC cryptography, over UDPv4 on the interface
  whose address is in $FZM_DDS_ADDRESS (default 127.0.0.1) and loopback;
  multicast discovery as in lan.xml; no shared memory. Every file comes from
  the security directory `fzm security init` writes, copied to the host:

    $FZM_SECURITY_DIR/ca.pem                               identity CA and permissions CA
    $FZM_SECURITY_DIR/governance.p7s                       the signed governance
    $FZM_SECURITY_DIR/identities/$FZM_IDENTITY/cert.pem    this process's certificate
    $FZM_SECURITY_DIR/identities/$FZM_IDENTITY/key.pem     its private key
    $FZM_SECURITY_DIR/identities/$FZM_IDENTITY/permissions.p7s  its signed permissions

  FZM_SECURITY_DIR and FZM_IDENTITY have no default: a process without them
  stops at start-up naming the variable, one whose files are missing names
  the file. Data sharing is never used with security (Fast DDS 2.9 refuses
  it for protected topics; fzm turns it off anyway).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fzm_secure_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>${FZM_DDS_ADDRESS:-127.0.0.1}</address>
          <!-- Peers on the same host: Fast DDS sends to a local address
               through loopback, so loopback must be allowed too. -->
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fzm_secure" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>fzm_secure_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- 30 s, not the 4 s of lan.xml: Fast DDS drops a peer whose
                 lease ran out and, secured, never authenticates it again
                 while it runs, so a peer that stalled past its lease (a
                 loaded machine) would stay unmatched for good
                 (docs/deploy.md, "Leases under DDS Security"). A crashed
                 peer is forgotten after 30 s; a restarted one is a new
                 participant and matches at once. -->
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
