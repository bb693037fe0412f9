canyon_add_test(gnc_test
  SOURCES control_allocation_test.cpp filters_test.cpp expression_test.cpp fms_test.cpp fms_geodetic_waypoint_test.cpp flight_performance_test.cpp estimated_flight_test.cpp no_allocation_test.cpp $<TARGET_OBJECTS:canyon_heap_counter> fcs_modes_test.cpp hover_thrust_estimator_test.cpp fcs_live_test.cpp unknown_mass_mission_test.cpp
  LIBS canyon_sim)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimation/CMakeLists.txt)
  add_subdirectory(estimation)
endif()
