<?xml version="1.0" encoding="UTF-8"?>
<!-- Fallback Cyclone DDS config: in the image as /opt/dive/share/cyclonedds.default.xml, and as
     /etc/dive/cyclonedds.xml when the repo's config/cyclonedds.xml does not exist.
     Container networking: the container's interface (eth0 on the compose bridge network) and the default
     SPDP multicast discovery, which works between containers on one Docker bridge. -->
<CycloneDDS xmlns="https://cdds.io/config" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" priority="default" multicast="default"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
