add_subdirectory(kinematics)
add_subdirectory(control)
add_subdirectory(canopen)
add_subdirectory(supervision)
