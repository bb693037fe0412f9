# Each model folder has its own test executable, listed in its own file.
foreach(part earth aero propulsion rigid_body vehicle wind world contact sensors fleet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
