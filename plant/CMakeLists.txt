add_subdirectory(kinematics)
add_subdirectory(faults)
add_subdirectory(truth)
add_subdirectory(canopen)
