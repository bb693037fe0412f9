# Contact and collisions: narrow phase and solver (pure), then the plant with contact
# (analytic ground, box worlds built with WorldBuilder, the S1000 on the ground and roofs),
# and vehicles colliding with each other (algorithm, and a scenario through Simulation).
canyon_add_test(contact_test
  SOURCES narrow_phase_test.cpp solver_test.cpp plant_contact_test.cpp vehicle_contact_test.cpp
          $<TARGET_OBJECTS:canyon_heap_counter>
  LIBS canyon_models_contact canyon_models_vehicle canyon_models_sensors canyon_gnc canyon_sim
)
