# The bridge: pure MCAP writer/reader (mcap/), DDS recording and playback
# (record/, play/) and the rover-bridge executable (app/).
add_subdirectory(mcap)
add_subdirectory(record)
add_subdirectory(play)
add_subdirectory(live)
add_subdirectory(scene)
add_subdirectory(app)
