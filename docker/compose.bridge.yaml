# roverlink stack on a user-defined bridge network (one container = one "host").
# NOT used on the development machine (its network rule allows loopback traffic
# only, and bridge networks use private ranges); for deployment hosts:
#
#   docker-compose -f docker/compose.bridge.yaml up
#
# DDS profile "bridge-network" (dds/bridge-network.xml, mounted read-only): UDPv4
# only, no shared memory (no shared /dev/shm between the containers), unicast
# discovery to the static addresses below (initial peers). Change the subnet and
# the addresses here AND in dds/bridge-network.xml together.
#
# Requires every process to accept the shared DDS flags (--dds-profile,
# --dds-profile-name; rover/dds/cli.hpp). rover-vehicle and rover-operator do.
version: "3.8"

x-rover: &rover
  image: ${ROVER_IMAGE:-roverlink/roverlink:local}
  environment:
    ROS_DOMAIN_ID: ${ROVER_DOMAIN_ID:-42}
  stop_signal: SIGTERM
  stop_grace_period: 15s
  restart: "no"
  shm_size: 64m

networks:
  roverlink:
    driver: bridge
    ipam:
      config:
        - subnet: 172.30.77.0/24

services:
  vehicle:
    <<: *rover
    networks:
      roverlink:
        ipv4_address: 172.30.77.10
    volumes:
      - ./dds:/etc/roverlink/dds:ro
    command:
      - vehicle
      - --config=/opt/roverlink/config/vehicle.toml
      - --course=${ROVER_COURSE:-step40}
      - --dds-profile=/etc/roverlink/dds/bridge-network.xml
      - --dds-profile-name=roverlink

  recorder:
    <<: *rover
    networks:
      roverlink:
        ipv4_address: 172.30.77.12
    volumes:
      - ./dds:/etc/roverlink/dds:ro
      - ${ROVER_OUTPUT_DIR:-./docker-output}/recordings:/data/recordings
    command:
      - bridge
      - record
      - --output=/data/recordings/roverlink.mcap
      - --dds-profile=/etc/roverlink/dds/bridge-network.xml
      - --dds-profile-name=roverlink
    depends_on:
      - vehicle

  operator:
    <<: *rover
    networks:
      roverlink:
        ipv4_address: 172.30.77.11
    volumes:
      - ./dds:/etc/roverlink/dds:ro
      - ${ROVER_OUTPUT_DIR:-./docker-output}/snapshots:/data/snapshots
    command:
      - operator
      - --config=/opt/roverlink/config/operator.toml
      - --mission=${ROVER_MISSION:-/opt/roverlink/missions/step_climb.mission}
      - --output-dir=/data/snapshots
      - --wait-for-vehicle=30
      - --dds-profile=/etc/roverlink/dds/bridge-network.xml
      - --dds-profile-name=roverlink
    depends_on:
      - vehicle
      - recorder
