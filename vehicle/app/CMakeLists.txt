# vehicle/app: see the issue that builds it.
