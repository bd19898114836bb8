# Tests that span processes: DDS layer tests (dds/), multi-process integration
# scenarios (integration/) and interop with independent readers and peers (interop/).
# Unit tests live next to the library they test.
add_subdirectory(dds)
