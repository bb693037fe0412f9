# Test plugins: shared libraries that misbehave in the ways load_plugin must report. They
# land beside the example plugin in <build>/lib.
foreach(plugin bad_abi throwing)
  add_library(canyon_test_plugin_${plugin} MODULE plugins/${plugin}_plugin.cpp)
  target_link_libraries(canyon_test_plugin_${plugin} PRIVATE canyon_runtime)
  set_target_properties(canyon_test_plugin_${plugin} PROPERTIES PREFIX "lib")
endforeach()

canyon_add_test(runtime_test
  SOURCES registry_test.cpp ports_test.cpp scheduler_test.cpp plugin_test.cpp live_parameters_test.cpp
  LIBS canyon_runtime)
add_dependencies(runtime_test canyon_example_plugin canyon_test_plugin_bad_abi
                 canyon_test_plugin_throwing)

# The registry at fleet scale (bytes and variables per truth-navigation S1000, find/match
# speed): builds a fleet scenario, hence canyon_sim.
canyon_add_test(registry_fleet_test SOURCES registry_fleet_test.cpp LIBS canyon_sim)
