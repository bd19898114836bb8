# The vehicle: the pure libraries (model, hw, sim, estimator, control, ros), the core
# without DDS or simulator, the simulator's plant module, and rover-vehicle.
add_subdirectory(model)
add_subdirectory(hw)
add_subdirectory(sim)
add_subdirectory(estimator)
add_subdirectory(assist)
add_subdirectory(control)
add_subdirectory(ros)
add_subdirectory(core)
add_subdirectory(sim_plant)
add_subdirectory(app)
