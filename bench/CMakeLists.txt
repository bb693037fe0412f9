# Google Benchmark programs (docs: bench/README.md). Speed is measured here, never asserted
# in tests.
add_executable(canyon_bench canyon_bench.cpp)
target_link_libraries(canyon_bench PRIVATE canyon_sim benchmark::benchmark benchmark::benchmark_main)
add_executable(world_bench world_bench.cpp)
target_link_libraries(world_bench PRIVATE canyon_models_world benchmark::benchmark benchmark::benchmark_main)
add_executable(lidar_bench lidar_bench.cpp)
target_link_libraries(lidar_bench PRIVATE canyon_models_sensors_ranging_algorithms benchmark::benchmark benchmark::benchmark_main)
add_executable(contact_bench contact_bench.cpp)
target_link_libraries(contact_bench PRIVATE canyon_models_vehicle benchmark::benchmark benchmark::benchmark_main)
add_executable(fleet_bench fleet_bench.cpp)
target_link_libraries(fleet_bench PRIVATE canyon_fleet canyon_sim benchmark::benchmark benchmark::benchmark_main)
