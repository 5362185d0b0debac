add_subdirectory(kinematics)
add_subdirectory(control)
add_subdirectory(canopen)
