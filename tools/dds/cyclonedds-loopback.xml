<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration used by every Zenith process and test (DESIGN.md §6).
     Everything stays on loopback: the defaults would pick the external interface and multicast.
     Loopback on Linux has no multicast, so discovery is unicast to 127.0.0.1, probing the
     participant indices up to MaxAutoParticipantIndex (the default 9 admits about ten processes
     per host; a bench running cases in parallel has more). The domain id comes from the process
     (each bench case has its own), so this file applies to any domain.
     LeaseDuration 5 s (default 10 s): a participant killed without goodbye is dropped that much
     later; the bench waits for that before it restarts a controller, whose new participant
     would take over the dead one's ports.
     HeartbeatInterval 5 ms (default 100 ms): a writer's flush waits for its readers' acks, which
     answer its heartbeats; at the default a process's exit waited up to 0.2 s for them, the
     largest fixed cost of a virtual-time case. Loopback carries the extra heartbeats freely.
     WriterLingerDuration 200 ms (default 1 s): how long a writer deleted with unacknowledged
     samples stays to deliver them. Zenith's processes wait for acknowledgements (up to 2 s)
     before deleting their writers; what is unacknowledged after that went to a reader that died
     without a goodbye (a killed bench), and each writer's full second delayed the exit. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <LeaseDuration>5 s</LeaseDuration>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <HeartbeatInterval min="1 ms" minsched="1 ms">5 ms</HeartbeatInterval>
      <WriterLingerDuration>200 ms</WriterLingerDuration>
    </Internal>
  </Domain>
</CycloneDDS>
