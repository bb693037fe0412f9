# Contact and collisions (seed §II-F): collision volumes, broad phase over the world mesh,
# narrow phase (separating axes; FCL's sphere-triangle test), impulse solver, vehicle-vehicle contact. Pure
# algorithms: core, config (the vehicle file's `collision:` section) and the world.
find_package(fcl REQUIRED)

add_library(canyon_models_contact
  collision_model.cpp
  narrow_phase.cpp
  contact_world.cpp
  contact_solver.cpp
  vehicle_contact.cpp
)
target_include_directories(canyon_models_contact PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_models_contact PUBLIC canyon_core canyon_config canyon_models_world PRIVATE fcl)
