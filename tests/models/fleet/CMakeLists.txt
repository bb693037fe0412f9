# Fleet separation monitor: a brute-force O(N^2) oracle on seeded random fleets, an analytic
# crossing, negative controls, zero allocation in steady state, and the config reader.
canyon_add_test(fleet_test
  SOURCES separation_test.cpp separation_config_test.cpp $<TARGET_OBJECTS:canyon_heap_counter>
  LIBS canyon_fleet
)
