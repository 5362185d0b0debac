add_subdirectory(kinematics)
add_subdirectory(faults)
