# The stack of compose.yaml secured with DDS Security (docs/SECURITY.md): an override
# that mounts one keystore read-only into every container and gives each service its
# own enclave through the ROS 2 variables (Enforce: a container whose files are
# missing, mis-signed or expired exits 2 instead of joining unsecured).
#
#   # once: a keystore owned by the image's user (uid 10001), made with the image's tool
#   mkdir -p docker/docker-keystore
#   docker run --rm --user 10001:10001 -v "$PWD/docker/docker-keystore:/keystore" \
#     roverlink/roverlink:local rover-keystore init /keystore
#   for e in vehicle operator recorder; do
#     docker run --rm --user 10001:10001 -v "$PWD/docker/docker-keystore:/keystore" \
#       roverlink/roverlink:local rover-keystore create-enclave /keystore $e
#   done
#   docker-compose -f docker/compose.yaml -f docker/compose.secure.yaml up
#
# Only the enclaves are mounted (keystore/enclaves): the CA private keys in
# keystore/private never enter a container. Keep that folder offline.
#
# Environment (besides compose.yaml's):
#   ROVER_KEYSTORE_DIR  host keystore folder (./docker-keystore, relative to this file)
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
