<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only (tests, CI, one-machine use): export
     CYCLONEDDS_URI=file://$PWD/io/dds/loopback.xml in every process (simulator, clients, ROS 2
     nodes). Unicast discovery to 127.0.0.1 needs ParticipantIndex auto in Cyclone 0.10. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
