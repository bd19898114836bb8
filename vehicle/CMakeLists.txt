# The vehicle: pure libraries (model, sim, estimator, control) and the one
# DDS-aware executable in app/.
add_subdirectory(model)
add_subdirectory(hw)
add_subdirectory(sim)
add_subdirectory(estimator)
add_subdirectory(control)
add_subdirectory(ros)
add_subdirectory(app)
