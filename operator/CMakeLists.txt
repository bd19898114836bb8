# The operator: command sources (input/), the pure dashboard renderer
# (dashboard/: state -> image, OpenCV only) and the executable (app/).
add_subdirectory(input)
add_subdirectory(dashboard)
add_subdirectory(app)
