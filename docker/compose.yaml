# The roles across containers: a shore server, zone nodes and (simulated) vehicles, one process
# per container, on one internal user network (172.28.0.0/24, no route out), discovering each
# other by unicast (the containers' DDS profile: UDP only, no multicast, initial peers = the
# network's first addresses). Every role writes into the results volume: roles/server/ (the
# server's result.json), roles/node-HOST/ and roles/vehicle-HOST/, each with traffic.json and
# wire.json (its eth0 counters); `aquafel-run SCENARIO --collect DIR` makes the report.
#   bash tools/containers.sh image       # local/aquafel:latest, no registry (docker/README.md)
#   docker-compose -f docker/compose.yaml up --abort-on-container-exit --exit-code-from server
# One service per identity of the fleet (server, node-0..3, vehicle-0..3: the 4-ASV missions),
# each with only its own identity as its secret: no container holds another's key or a CA key.
# Add a boat: `aquafel-pki issue docker/pki vehicle/4`, export again, and a vehicle-4 service and
# secret as the others. Configuration is mounted, not baked in: the DDS profile is bind-mounted
# read-only at /etc/aquafel/dds.xml (compose 1.29 ignores `configs:` outside a swarm; file
# `secrets:` it does mount, under /run/secrets). The same topology runs without Docker, in
# network namespaces, with
#   sudo aquafel-run scenarios/ypacarai-4asv-federated.yaml --isolate --dds-profile docker/dds-containers.xml --out DIR
# Environment: AQUAFEL_IMAGE (default local/aquafel:latest), AQUAFEL_SCENARIO (a path in the
# image's /opt/aquafel/share/aquafel, default the 4-ASV federated mission), AQUAFEL_DOMAIN
# (default 11, the scenario's), AQUAFEL_PKI_DIR (default ./pki).
# DDS Security is on: make the fleet's PKI and one export per identity first, next to this file:
#   aquafel-pki init docker/pki --vehicles 4 && aquafel-pki export docker/pki all docker/pki/export
# and each service mounts docker/pki/export/<identity> at /run/secrets/aquafel_pki ($AQUAFEL_PKI).
version: "3.8"

x-role: &role
  image: ${AQUAFEL_IMAGE:-local/aquafel:latest}
  pull_policy: never  # newer compose; 1.29 ignores it (and would pull a missing image: build it first)
  entrypoint: ["aquafel-entry"]
  environment:
    SKIP_DEFAULT_XML_FILE: "1"
    AQUAFEL_PKI: /run/secrets/aquafel_pki
  networks: [aquafel]
  volumes:
    - results:/results
    - ./dds-containers.xml:/etc/aquafel/dds.xml:ro

services:
  server:
    <<: *role
    secrets: [{source: pki_server, target: aquafel_pki}]
    command: ["server", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  node-0:
    <<: *role
    secrets: [{source: pki_node_0, target: aquafel_pki}]
    command: ["node", "--id", "0", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  node-1:
    <<: *role
    secrets: [{source: pki_node_1, target: aquafel_pki}]
    command: ["node", "--id", "1", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  node-2:
    <<: *role
    secrets: [{source: pki_node_2, target: aquafel_pki}]
    command: ["node", "--id", "2", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  node-3:
    <<: *role
    secrets: [{source: pki_node_3, target: aquafel_pki}]
    command: ["node", "--id", "3", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  vehicle-0:
    <<: *role
    secrets: [{source: pki_vehicle_0, target: aquafel_pki}]
    command: ["vehicle", "--id", "0", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  vehicle-1:
    <<: *role
    secrets: [{source: pki_vehicle_1, target: aquafel_pki}]
    command: ["vehicle", "--id", "1", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  vehicle-2:
    <<: *role
    secrets: [{source: pki_vehicle_2, target: aquafel_pki}]
    command: ["vehicle", "--id", "2", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  vehicle-3:
    <<: *role
    secrets: [{source: pki_vehicle_3, target: aquafel_pki}]
    command: ["vehicle", "--id", "3", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

networks:
  aquafel:
    driver: bridge
    internal: true
    driver_opts:
      com.docker.network.bridge.name: aqf-ctr0
      com.docker.network.bridge.enable_ip_masquerade: "false"
    ipam:
      config:
        - subnet: 172.28.0.0/24

volumes:
  results:

secrets:  # each identity's export (aquafel-pki export DIR all DIR/export)
  pki_server:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/server
  pki_node_0:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/node-0
  pki_node_1:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/node-1
  pki_node_2:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/node-2
  pki_node_3:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/node-3
  pki_vehicle_0:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/vehicle-0
  pki_vehicle_1:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/vehicle-1
  pki_vehicle_2:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/vehicle-2
  pki_vehicle_3:
    file: ${AQUAFEL_PKI_DIR:-./pki}/export/vehicle-3
