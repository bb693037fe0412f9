# Vehicle model physics: trim equilibria, symmetry, propulsion/electrical coupling, and the
# plant's zero-allocation step. The shipped vehicle files (data/vehicles) are loaded the
# way `canyon trim` loads them. Allocations are counted by
# tests/support/heap_counter.cpp.
canyon_add_test(vehicle_test
  SOURCES
    vehicle_test_util.cpp
    trim_test.cpp
    symmetry_test.cpp
    propulsion_coupling_test.cpp
    aero_coupling_test.cpp
    no_allocation_test.cpp
    vehicle_catalog_test.cpp
    payload_test.cpp
    $<TARGET_OBJECTS:canyon_heap_counter>
  LIBS canyon_models_vehicle canyon_sim
)
