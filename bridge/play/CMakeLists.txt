# bridge/play: see the issue that builds it.
