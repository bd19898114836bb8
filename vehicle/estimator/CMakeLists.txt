# vehicle/estimator: see the issue that builds it (in progress).
