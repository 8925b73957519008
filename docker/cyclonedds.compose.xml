<?xml version="1.0" encoding="UTF-8"?>
<!-- Compose overlay on config/cyclonedds.xml (docker-compose.yml sets
     CYCLONEDDS_URI=file:///etc/dive/cyclonedds.xml,file:///etc/dive-compose/cyclonedds.xml; later sources win for
     single settings, Peer lists add up).

     Unicast discovery between the services by their compose DNS names instead of SPDP multicast, because a
     container that is disconnected from the network and connected again (`docker network disconnect` /
     `connect`, the e2e network cut) gets a NEW interface (eth0 comes back as eth1, new ifindex): Cyclone DDS 0.10
     picks its interface once at start, so the process loses its multicast group membership and every multicast
     send fails ("ddsi_udp_conn_write to udp/239.255.0.1:7400 failed"), and it is never rediscovered. Unicast keeps
     working (same IP address; sockets bound to the address, not the device), and Peers are pinged every SPDP
     interval for ever, so both sides find each other again within seconds.

     A name that does not resolve when a process starts (a service started later, or not running) is skipped with
     "add_peer_addresses: <name>: unknown address"; that is harmless: for any pair of services, the one started
     later resolves the other, and its pings make the first one answer. Clients such as divectl (the cli service)
     list all servers and are answered directly, so they need not be listed. -->
<CycloneDDS xmlns="https://cdds.io/config" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <Peers>
        <Peer address="plant"/>
        <Peer address="autopilot"/>
        <Peer address="watchdog"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
