# bridge/record: see the issue that builds it.
