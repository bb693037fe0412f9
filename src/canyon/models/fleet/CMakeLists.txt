# Fleet-level algorithms (docs/models/separation.md): the separation monitor (pure, on
# canyon_core) and its config reader (canyon_config).
add_library(canyon_fleet
  separation.cpp
  separation_config.cpp
)
target_include_directories(canyon_fleet PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(canyon_fleet PUBLIC canyon_core canyon_config)
