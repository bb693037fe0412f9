# Physical models, one library per folder (pure algorithms link only canyon_core; module
# adapters sit beside them in their folder's library); canyon_models aggregates them.
foreach(part earth aero propulsion wind world)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

add_library(canyon_models_rigid_body rigid_body/rigid_body.cpp)
target_include_directories(canyon_models_rigid_body PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_models_rigid_body PUBLIC canyon_core)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vehicle/CMakeLists.txt)
  add_subdirectory(vehicle)
endif()

# Contact (FCL narrow phase against the world) and sensors come after the vehicle and the
# world they read.
foreach(part contact sensors)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

add_library(canyon_models INTERFACE)
target_link_libraries(canyon_models INTERFACE canyon_models_rigid_body)
foreach(part earth aero propulsion vehicle wind world contact sensors sensors_inertial sensors_gnss
             sensors_ranging)
  if(TARGET canyon_models_${part})
    target_link_libraries(canyon_models INTERFACE canyon_models_${part})
  endif()
endforeach()
add_subdirectory(fleet)  # canyon_fleet: separation monitor (docs/models/separation.md)
