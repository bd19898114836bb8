# The stack of compose.yaml secured with DDS Security (docs/SECURITY.md): an override
# that mounts one keystore read-only into every container and gives each service its
# own enclave through the ROS 2 variables (Enforce: a container whose files are
# missing, mis-signed or expired exits 2 instead of joining unsecured), plus the
# Foxglove live server (`live`) on its enclave, asking every client for the token it
# writes to <output>/live/token (it logs the URL to open; docs/LIVE.md "Access").
#
#   # once: a keystore owned by the image's user (uid 10001), made with the image's tool
#   mkdir -p docker/docker-keystore
#   docker run --rm --user 10001:10001 -v "$PWD/docker/docker-keystore:/keystore" \
#     roverlink/roverlink:local rover-keystore init /keystore
#   for e in sim vehicle operator recorder live; do
#     docker run --rm --user 10001:10001 -v "$PWD/docker/docker-keystore:/keystore" \
#       roverlink/roverlink:local rover-keystore create-enclave /keystore $e
#   done
#   mkdir -p docker/docker-output/live && sudo chown 10001:10001 docker/docker-output/live
#   docker-compose -f docker/compose.yaml -f docker/compose.secure.yaml up
#
# `docker/smoke-test.sh --secure` does all of this and checks it. Only the enclaves
# are mounted (keystore/enclaves): the CA private keys in keystore/private never enter
# a container. Keep that folder offline.
#
# Environment (besides compose.yaml's):
#   ROVER_KEYSTORE_DIR  host keystore folder (./docker-keystore, relative to this file)
#   ROVER_LIVE_PORT     the live server's port on the host network (8765)
version: "3.8"

x-secure-env: &secure-env
  ROS_SECURITY_ENABLE: "true"
  ROS_SECURITY_STRATEGY: Enforce
  ROS_SECURITY_KEYSTORE: /keystore

services:
  vehicle:
    environment:
      <<: *secure-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: vehicle
    volumes:
      - ${ROVER_KEYSTORE_DIR:-./docker-keystore}/enclaves:/keystore/enclaves:ro

  recorder:
    environment:
      <<: *secure-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: recorder
    volumes:
      - ${ROVER_KEYSTORE_DIR:-./docker-keystore}/enclaves:/keystore/enclaves:ro

  operator:
    environment:
      <<: *secure-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: operator
    volumes:
      - ${ROVER_KEYSTORE_DIR:-./docker-keystore}/enclaves:/keystore/enclaves:ro

  sim:
    environment:
      <<: *secure-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: sim
    volumes:
      - ${ROVER_KEYSTORE_DIR:-./docker-keystore}/enclaves:/keystore/enclaves:ro

  live:
    image: ${ROVER_IMAGE:-roverlink/roverlink:local}
    network_mode: host
    ipc: host
    stop_signal: SIGTERM
    stop_grace_period: 15s
    restart: "no"
    environment:
      <<: *secure-env
      ROS_DOMAIN_ID: ${ROVER_DOMAIN_ID:-42}
      ROS_SECURITY_ENCLAVE_OVERRIDE: live
    # Loopback only (the host network): a remote viewer comes through an SSH tunnel,
    # or with --address and TLS (--tls-cert, --tls-key, --tls-client-ca).
    command:
      - bridge
      - live
      - --port=${ROVER_LIVE_PORT:-8765}
      - --token-file=/data/live/token
    volumes:
      - ${ROVER_KEYSTORE_DIR:-./docker-keystore}/enclaves:/keystore/enclaves:ro
      - ${ROVER_OUTPUT_DIR:-./docker-output}/live:/data/live
    depends_on:
      - vehicle
