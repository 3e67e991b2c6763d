<!-- dpwsweep DDS template: many DDS processes per host — e.g. dozens of one-slot
     workers (one-slot dpw-worker processes, compose's scale worker=N) — with unicast
     discovery. Cyclone finds about 10 processes per host by default; with ParticipantIndex
     auto each process takes a free index and discovery probes up to
     MaxAutoParticipantIndex on every peer, so set it to at least the processes per host.
     (Multicast discovery has no such limit: with lan-multicast.xml you need none of this.)
     Replace the peer list with your hosts; 127.0.0.1 alone keeps it on one machine. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>200</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="10.0.0.1"/>
        <Peer address="10.0.0.2"/>
        <Peer address="10.0.0.3"/>
      </Peers>
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <!-- Many writers to one coordinator: more socket buffer, same writer watermark. -->
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
