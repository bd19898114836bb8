# operator/input: see the issue that builds it.
