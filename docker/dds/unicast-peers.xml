<!-- dpwsweep DDS template: hosts without multicast between them (most clouds, VPNs,
     several subnets). Every process gets the same list of every host (coordinator and
     workers, addresses or DNS names), and discovers by unicast to each. Replace the three
     example addresses with yours. On the command line instead: the interface option
     and one peer option per host (interface eth0, peer 10.0.0.1, peer 10.0.0.2, …). -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- DDS processes per host that discovery finds: one per worker process (+ the
           coordinator, + a status reader). Raise it for many workers per host. -->
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="10.0.0.1"/>
        <Peer address="10.0.0.2"/>
        <Peer address="10.0.0.3"/>
      </Peers>
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <Internal><Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks></Internal>
  </Domain>
</CycloneDDS>
