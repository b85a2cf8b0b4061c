# The roles across containers: a shore server, zone nodes and (simulated) vehicles, one process
# per container, on one internal user network (172.28.0.0/24, no route out), discovering each
# other by unicast (the containers' DDS profile: UDP only, no multicast, initial peers = the
# network's first addresses). Every role writes into the results volume: roles/server/ (the
# server's result.json), roles/node-HOST/ and roles/vehicle-HOST/, each with traffic.json and
# wire.json (its eth0 counters); `aquafel-run SCENARIO --collect DIR` makes the report.
#   bash tools/containers.sh image       # local/aquafel:latest, no registry (docker/README.md)
#   docker-compose -f docker/compose.yaml up --scale node=4 --scale vehicle=4 \
#     --abort-on-container-exit --exit-code-from server
# Vehicles and nodes take their ids from the server (--id auto), so they scale freely (as many
# as the scenario's fleet). Configuration is mounted, not baked in: the DDS profile is bind-mounted
# read-only at /etc/aquafel/dds.xml (compose 1.29 ignores `configs:` outside a swarm; DDS Security
# can add its PKI as file `secrets:`, which it does mount, under /run/secrets). The same topology runs without Docker, in network namespaces, with
#   sudo aquafel-run scenarios/ypacarai-4asv-federated.yaml --isolate --dds-profile docker/dds-containers.xml --out DIR
# Environment: AQUAFEL_IMAGE (default local/aquafel:latest), AQUAFEL_SCENARIO (a path in the
# image's /opt/aquafel/share/aquafel, default the 4-ASV federated mission), AQUAFEL_DOMAIN
# (default 11, the scenario's).
# DDS Security is on: the fleet's PKI is mounted as the secret aquafel_pki (make it first, next to
# this file: aquafel-pki init docker/pki --vehicles 4); every role reads it from $AQUAFEL_PKI.
version: "3.8"

x-role: &role
  image: ${AQUAFEL_IMAGE:-local/aquafel:latest}
  pull_policy: never  # newer compose; 1.29 ignores it (and would pull a missing image: build it first)
  entrypoint: ["aquafel-entry"]
  environment:
    SKIP_DEFAULT_XML_FILE: "1"
    AQUAFEL_PKI: /run/secrets/aquafel_pki
  secrets: [aquafel_pki]
  networks: [aquafel]
  volumes:
    - results:/results
    - ./dds-containers.xml:/etc/aquafel/dds.xml:ro

services:
  server:
    <<: *role
    command: ["server", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]

  node:
    <<: *role
    command: ["node", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}", "--id", "auto",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]
    deploy:
      replicas: 4

  vehicle:
    <<: *role
    command: ["vehicle", "--scenario", "${AQUAFEL_SCENARIO:-scenarios/ypacarai-4asv-federated.yaml}", "--id", "auto",
              "--domain", "${AQUAFEL_DOMAIN:-11}",
              "--transport", "xml", "--xml", "/etc/aquafel/dds.xml", "--xml-profile", "aquafel-container"]
    deploy:
      replicas: 4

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

secrets:
  aquafel_pki:
    file: ${AQUAFEL_PKI_DIR:-./pki}  # the fleet's PKI (aquafel-pki init DIR); default docker/pki
