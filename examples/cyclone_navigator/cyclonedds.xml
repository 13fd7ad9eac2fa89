<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration for the example navigator: loopback only.

  Left to itself Cyclone DDS 0.10 picks the "best" non-loopback interface and
  sends its discovery there. fuzzymotion's own processes (Fast DDS through
  common/dds) send nothing off 127.0.0.1, so neither may this one.

  - NetworkInterface "lo" with multicast="true": Linux's lo has no MULTICAST
    flag, so Cyclone would not use multicast on it unless told; Fast DDS
    announces its participants (SPDP) by multicast on lo, 239.255.0.1, and
    Cyclone must hear them there.
  - AllowMulticast true: discovery and data may use that multicast.

  The program sets CYCLONEDDS_URI to this file unless the user already set
  it (or passes another with cyclone-navigator &#45;&#45;cyclone-config FILE).
  Domain id: "any", the program passes the id itself (&#45;&#45;domain, else
  $FZM_DOMAIN, else 0, as every fzm process).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
