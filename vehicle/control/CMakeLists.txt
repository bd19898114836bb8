# vehicle/control: see the issue that builds it.
