<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 on the loopback interface only (the tests, the bench, splits on one host):
     CYCLONEDDS_URI=file://$PWD/plugins/dds/cyclonedds_loopback.xml. Loopback has no multicast,
     so discovery goes to the local ports by unicast (Peers). Loopback's MTU is 64 KiB, so a
     640x480 BGR frame goes in 15 datagrams of 64 KB instead of ~690 of the default 1344 B
     (dds_hop_bench: p50 0.97 -> 0.45 ms, 428 -> 795 frames/s), and the writer may hold 8 MB
     unacknowledged before it throttles (default 500 kB, less than one frame). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>65000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
