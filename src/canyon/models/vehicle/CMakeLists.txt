# Pure model (vehicle_params, vehicle_model) and its module adapter (multicopter_plant).
add_library(canyon_models_vehicle
  vehicle_params.cpp
  vehicle_catalog.cpp
  vehicle_model.cpp
  multicopter_plant.cpp
  trim.cpp
)
target_include_directories(canyon_models_vehicle PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_models_vehicle PUBLIC
  canyon_models_rigid_body canyon_models_aero canyon_models_earth canyon_models_propulsion
  canyon_models_contact canyon_runtime canyon_config)
