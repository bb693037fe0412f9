add_library(canyon_gnc
  open_loop/motor_command_profile.cpp
  control/control_allocation.cpp
  fcs/flight_control.cpp
  fcs/hover_thrust_estimator.cpp
  fcs/fcs_module.cpp
  fcs/autopilot_panel.cpp
  fms/fms_module.cpp
)
target_include_directories(canyon_gnc PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_gnc PUBLIC canyon_runtime canyon_models_vehicle)

# State estimation (INS/GNSS EKF) in its own library: flight code that flies on truth does
# not need it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimation/CMakeLists.txt)
  add_subdirectory(estimation)
endif()
