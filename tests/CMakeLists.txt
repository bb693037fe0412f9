include(GoogleTest)

# canyon_add_test(NAME SOURCES ... LIBS ...): one test executable per folder keeps link
# steps few (CI builds on two cores).
function(canyon_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE CANYON_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

# Counting allocator for the zero-allocation tests (tests/support/heap_counter.hpp).
add_library(canyon_heap_counter OBJECT support/heap_counter.cpp)

# Folders: core, config, runtime, models/<part>, sim, apps (CLI end to end), validation
# (NASA check cases and other references nobody here wrote).
foreach(folder core config runtime models gnc sim apps validation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()

# The plotting script (python/canyon_plot.py): pytest on synthetic run directories, with
# Debian's python3-pytest and python3-matplotlib; skipped (not failed) when either is missing.
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import pytest, matplotlib"
                  RESULT_VARIABLE CANYON_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(CANYON_PYTEST_MISSING EQUAL 0)
    add_test(NAME python.canyon_plot
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.canyon_plot PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "python3-pytest or python3-matplotlib missing: python.canyon_plot test not registered")
  endif()
endif()
