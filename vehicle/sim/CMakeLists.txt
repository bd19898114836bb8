# vehicle/sim: see the issue that builds it.
