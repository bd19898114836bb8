# bridge/mcap: see the issue that builds it.
