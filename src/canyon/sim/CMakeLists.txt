add_library(canyon_sim
  simulation.cpp
  builtin_modules.cpp
  world_config.cpp
  vehicles.cpp
  fleet_monitor.cpp
  vehicle_contact_hook.cpp
)
target_include_directories(canyon_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_sim PUBLIC canyon_io canyon_runtime canyon_config canyon_models canyon_gnc canyon_fleet)
target_compile_definitions(canyon_sim PRIVATE CANYON_BINARY_LIB_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
foreach(lib canyon_gnc_estimation)
  if(TARGET ${lib})
    target_link_libraries(canyon_sim PUBLIC ${lib})
  endif()
endforeach()
