# The roles across containers: a shore server, zone nodes and (simulated) vehicles on one user
# network (172.28.0.0/24), discovering each other by unicast (docker/dds-containers.xml: UDP only,
# no multicast, initial peers = the network's first addresses); results on a volume.
#   docker build -f docker/Dockerfile -t aquafel:latest .
#   docker-compose -f docker/compose.yaml up --scale node=4 --scale vehicle=4
# Vehicles and nodes take their ids from the server (--id auto), so they scale freely (as many
# as the scenario's fleet). The same topology runs without Docker, in network namespaces, with
#   sudo aquafel-run scenarios/ypacarai-4asv-federated.yaml --isolate --dds-profile docker/dds-containers.xml --out DIR
# DDS Security is on: the fleet's PKI is mounted as the secret aquafel_pki (make it first, next to
# this file: aquafel-pki init docker/pki --vehicles 4); every role reads it from $AQUAFEL_PKI.
version: "3.8"

x-role: &role
  image: aquafel:latest
  environment:
    SKIP_DEFAULT_XML_FILE: "1"
    SCENARIO: scenarios/ypacarai-4asv-federated.yaml
    AQUAFEL_PKI: /run/secrets/aquafel_pki
  secrets: [aquafel_pki]
  networks: [aquafel]

services:
  server:
    <<: *role
    command: ["aquafel-server", "--scenario", "scenarios/ypacarai-4asv-federated.yaml",
              "--transport", "xml", "--xml", "docker/dds-containers.xml", "--xml-profile", "aquafel-container",
              "--out", "/results/server"]
    volumes: ["results:/results"]

  node:
    <<: *role
    command: ["aquafel-node", "--scenario", "scenarios/ypacarai-4asv-federated.yaml", "--id", "auto",
              "--transport", "xml", "--xml", "docker/dds-containers.xml", "--xml-profile", "aquafel-container"]
    deploy:
      replicas: 4

  vehicle:
    <<: *role
    command: ["aquafel-vehicle", "--scenario", "scenarios/ypacarai-4asv-federated.yaml", "--id", "auto",
              "--transport", "xml", "--xml", "docker/dds-containers.xml", "--xml-profile", "aquafel-container"]
    deploy:
      replicas: 4

networks:
  aquafel:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.0.0/24

volumes:
  results:

secrets:
  aquafel_pki:
    file: ./pki
