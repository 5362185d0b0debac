# Engineer tools.
add_library(zenith_workspace_analysis zenith_kin/workspace_analysis.cpp)
target_link_libraries(zenith_workspace_analysis PUBLIC zenith_controller_kinematics PRIVATE zenith_warnings)

add_executable(zenith-kin zenith_kin/zenith_kin_main.cpp zenith_kin/fk_command.cpp)
target_link_libraries(zenith-kin PRIVATE zenith_workspace_analysis zenith_controller_kinematics
                                         CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json zenith_warnings)
