<!-- dpwsweep DDS template: many WORKER processes per host — e.g. dozens or hundreds of
     one-slot dpw-worker processes (compose's scale worker=N) — with unicast discovery.
     For workers only: each takes no participant index (ephemeral ports) and announces
     itself to the coordinators' indices 0..MaxAutoParticipantIndex on every peer, so a
     coordinator learns of every worker and answers it, while no worker ever learns of
     another (discovery and its security handshakes grow with the workers, not with their
     square). The coordinator uses unicast-peers.xml, or the interface and peer options,
     which give it an index. This is what `dpw-worker --interface eth0 --peer …` does.
     Replace the peer list with your hosts; 127.0.0.1 alone keeps it on one machine. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>none</ParticipantIndex>
      <!-- announce every second: a coordinator started later finds the worker at once -->
      <SPDPInterval>1 s</SPDPInterval>
      <!-- the coordinators (and other non-worker DDS processes) per host: 0..16 -->
      <MaxAutoParticipantIndex>16</MaxAutoParticipantIndex>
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
