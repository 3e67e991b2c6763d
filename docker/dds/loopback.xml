<!-- dpwsweep DDS template: every process on ONE machine (or containers sharing the host's
     network namespace: compose's network_mode host, podman run's network host). Traffic stays
     on the loopback interface: unicast discovery to 127.0.0.1, no multicast (lo has no
     multicast flag). The configuration the coordinator uses by default (without its
     network option). Give it to a process as dds-config file:///opt/dpwsweep/dds/loopback.xml
     (the image's copy) or in CYCLONEDDS_URI. (XML comments cannot hold two dashes: options
     are named here without them; see docs/deploy.md.) -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Each process takes the first free participant index; unicast discovery probes
           indices 0..MaxAutoParticipantIndex on every peer: one per DDS process. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
      <!-- A killed process is noticed (and its jobs reassigned) after this. -->
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <!-- A dead but not yet expired reader must not stall the writers. -->
    <Internal><Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks></Internal>
  </Domain>
</CycloneDDS>
