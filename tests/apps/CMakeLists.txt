# Runs the real `canyon` binary; the config layer reads vehicle data for the physics checks.
canyon_add_test(apps_test SOURCES cli_test.cpp world_command_test.cpp LIBS canyon_config nlohmann_json::nlohmann_json)
add_dependencies(apps_test canyon)
