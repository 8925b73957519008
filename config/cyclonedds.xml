<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration for the dive-plane autopilot.
  Select it with   CYCLONEDDS_URI=file:///path/to/config/cyclonedds.xml
  (tests/dds sets it for dds_layer_test; docker/ mounts it into the services).

  One file for both places it runs:
  - docker compose bridge network: the interface is picked automatically (the container's eth0),
    and participants find each other by SPDP multicast, which a Linux bridge forwards.
  - one host, loopback only (CI, laptops without a network): export DIVE_DDS_AUTODETERMINE=false
    DIVE_DDS_INTERFACE=lo. Cyclone disables multicast on lo, so discovery falls back to the unicast
    peer list below (localhost, participant indices 0..MaxAutoParticipantIndex).
  Participants in one process (as in dds_layer_test) match locally and need neither.

  Values may reference environment variables as ${NAME:-default}; CYCLONEDDS_URI may append XML
  fragments that override this file, e.g. "file://.../cyclonedds.xml,<Tracing><Verbosity>config</Verbosity></Tracing>".
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- name is only used when autodetermine is false -->
        <NetworkInterface autodetermine="${DIVE_DDS_AUTODETERMINE:-true}" name="${DIVE_DDS_INTERFACE:-}"
                          priority="default" multicast="default" />
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <!-- A fixed index per process (auto: first free one) gives predictable unicast ports, so
           the localhost peer list can reach every process on the host. 100, was 20: with 20 the 21st
           participant on one host failed to start ("Failed to find a free participant index"), which is
           7 vehicles run as one process per service (issue 12). A fleet process serves many vehicles with
           one participant (docs/fleet.md), but one-process-per-vehicle deployments and the comparison
           runs need more. The cost is one SPDP ping per index and peer every SPDP interval (30 s).
           Unicast port 7400 + 250 * domain + 10 + 2 * index + 1 stays below 65536 for domain ids up to
           230 (the range the CLI, the permissions and the test domain pool use), and indices up to 119
           never reach the next domain's ports. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="localhost" />
      </Peers>
      <!-- How long a silent remote participant (a crashed, killed or paused service) and its readers and
           writers are kept before they are dropped. 10 s, Cyclone's default; it was 2 s. Measured with DDS
           Security (issue 10): a participant dropped by lease expiry has to redo the authentication handshake
           when it speaks again, and in libddsc 0.10.2 that handshake timed out ("fsm: handshake ... failed:
           (1) Timed out") and was not retried, so after a 3 s SIGSTOP of the plant, or a >2 s freeze of the
           autopilot, plant and autopilot never matched again (restart_plant_pause_*, failover_freeze_and_thaw
           failed; both pass at 10 s). Failover does not wait for this lease: writer liveliness has its own,
           shorter leases (config/qos.yaml), and a restarted process is a new participant. -->
      <LeaseDuration>10 s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- How soon a writer with unacknowledged samples asks its readers to acknowledge (scheduled heartbeats;
           piggybacked ones at most every min). 5 ms, Cyclone's default is 100 ms: a lockstep plant waits for
           its readers' acknowledgements every services.yaml plant.lockstep_ack_period_steps states, and with
           the default each wait lasted until the next heartbeat, 130-180 ms (a 1800 s faults soak took 47 s of
           wall time, every wait timing out at 0.1 s); with 5 ms the waits take 5-10 ms (600 s calm in 3.5 s).
           Only writers with unacknowledged data send them: at 50 Hz realtime a sample is acknowledged within
           milliseconds. -->
      <HeartbeatInterval min="1 ms" minsched="2 ms" max="8 s">5 ms</HeartbeatInterval>
    </Internal>
    <Tracing>
      <Verbosity>${CYCLONEDDS_VERBOSITY:-warning}</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
