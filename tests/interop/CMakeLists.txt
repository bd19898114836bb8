# Interop with independent implementations: a Cyclone DDS peer (another vendor,
# its own IDL compiler) and, in bridge/mcap, the Node MCAP reader.
add_subdirectory(cyclone_peer)
