# roverlink stack on one host, deployed like a robot's: sim (rover-sim, the simulator
# behind the driver contract, on the step40 course, as a robot's drivers would be),
# vehicle (rover-vehicle --plant dds on its frames), operator (runs
# missions/step_climb.mission, writes PNG dashboard snapshots, exits) and recorder
# (rover-bridge record: every topic into one MCAP file until stopped).
#
#   docker-compose -f docker/compose.yaml up          (docker-compose 1.29 or `docker compose`)
#   docker/smoke-test.sh                               (builds, runs, checks; docs/CONTAINERS.md)
#
# DDS profile "localhost" (the processes' default): host network + host IPC, so the
# three containers talk exactly as three processes on one machine do: Fast DDS
# shared memory (needs the shared /dev/shm of `ipc: host`) plus UDPv4 on 127.0.0.1
# with unicast discovery to 127.0.0.1. No bridge network, nothing leaves loopback.
# For containers on a user-defined bridge network (or separate hosts) use
# compose.bridge.yaml + dds/bridge-network.xml instead.
#
# Environment (all optional):
#   ROVER_IMAGE       image to run                  (roverlink/roverlink:local)
#   ROVER_DOMAIN_ID   DDS domain of the stack       (42; pick a free one: the host
#                     network is shared with every other DDS process on the machine)
#   ROVER_OUTPUT_DIR  host folder for snapshots/ and recordings/ (./docker-output,
#                     relative to this file); must be writable by uid 10001
#   ROVER_COURSE      simulator course              (step40)
#   ROVER_MISSION     mission file in the image     (/opt/roverlink/missions/step_climb.mission)
version: "3.8"

x-rover: &rover
  image: ${ROVER_IMAGE:-roverlink/roverlink:local}
  network_mode: host
  ipc: host
  environment:
    ROS_DOMAIN_ID: ${ROVER_DOMAIN_ID:-42}
  stop_signal: SIGTERM
  stop_grace_period: 15s
  restart: "no"

services:
  sim:
    <<: *rover
    # The drivers: frames on rt/rover/sensors, setpoints from rt/rover/wheel_cmd, until
    # stopped (SIGTERM: clean stop, exit 0).
    command:
      - sim
      - --config=/opt/roverlink/config/sim.toml
      - --course=${ROVER_COURSE:-step40}

  vehicle:
    <<: *rover
    # Runs until stopped (SIGTERM: clean stop, exit 0).
    command:
      - vehicle
      - --config=/opt/roverlink/config/vehicle.toml
      - --plant=dds
    depends_on:
      - sim

  recorder:
    <<: *rover
    # Records for the run; SIGTERM finalises the file (summary + footer).
    command:
      - bridge
      - record
      - --output=/data/recordings/roverlink.mcap
    volumes:
      - ${ROVER_OUTPUT_DIR:-./docker-output}/recordings:/data/recordings
      - ${ROVER_OUTPUT_DIR:-./docker-output}/snapshots:/data/snapshots
    depends_on:
      - vehicle

  operator:
    <<: *rover
    # Drives the mission and exits (the mission clock starts at the first state).
    command:
      - operator
      - --config=/opt/roverlink/config/operator.toml
      - --mission=${ROVER_MISSION:-/opt/roverlink/missions/step_climb.mission}
      - --output-dir=/data/snapshots
      - --wait-for-vehicle=30
    volumes:
      - ${ROVER_OUTPUT_DIR:-./docker-output}/snapshots:/data/snapshots
      - ${ROVER_OUTPUT_DIR:-./docker-output}/recordings:/data/recordings
    depends_on:
      - vehicle
      - recorder
