<?xml version="1.0" encoding="UTF-8"?>
<!-- All traffic on 127.0.0.1: the loopback interface only, no multicast, discovery by unicast to
     the local host. ParticipantIndex=auto gives each participant its own port so the peers find
     each other; MaxAutoParticipantIndex bounds the participants per host (here 21 per domain).
     Shared memory stays off (Cyclone's default; it would need the iox-roudi daemon). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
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
