# Earth: WGS-84 geodesy, J2 gravitation, U.S. Standard Atmosphere 1976.
add_library(canyon_models_earth
  wgs84.cpp
  gravity.cpp
  atmosphere.cpp
  geo_position.cpp
)
# canyon_config: geo_position decodes positions written in configuration files.
target_link_libraries(canyon_models_earth PUBLIC canyon_core canyon_config PRIVATE ${GeographicLib_LIBRARIES})
# GeographicLib stays an implementation detail: no public header includes it.
target_include_directories(canyon_models_earth PRIVATE ${GeographicLib_INCLUDE_DIRS})
