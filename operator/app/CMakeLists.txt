# operator/app: see the issue that builds it.
