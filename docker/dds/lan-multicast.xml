<!-- dpwsweep DDS template: hosts on one LAN (one subnet, multicast passes between them:
     a switch, a bridge, a VLAN). Discovery by multicast (239.255.0.1), so nothing lists
     the hosts: start workers anywhere on the LAN. Put the interface that faces the LAN in
     NetworkInterface: by name (eth0, enp3s0) or by address (address="192.168.1.20");
     autodetermine="true" lets Cyclone pick the first multicast-capable one.
     On the command line instead: the interface option, interface eth0. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <!-- How fast a lost host (power, cable) is noticed; Cyclone's default is 10 s. -->
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <Internal><Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks></Internal>
  </Domain>
</CycloneDDS>
