# The tests compare against GeographicLib directly (Geodesic, LocalCartesian, NormalGravity).
canyon_add_test(earth_test
  SOURCES wgs84_test.cpp gravity_test.cpp atmosphere_test.cpp geo_position_test.cpp
  LIBS canyon_models_earth ${GeographicLib_LIBRARIES}
)
target_include_directories(earth_test PRIVATE ${GeographicLib_INCLUDE_DIRS})
