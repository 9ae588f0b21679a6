# Tests mirror the rooms. Labels: engine, verify, app, geometry, render; `extended` marks long
# studies that the default run (ctest -LE extended) leaves out.
add_subdirectory(engine)
if(ROCKLAB_HAVE_GEOMETRY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/geometry/CMakeLists.txt)
  add_subdirectory(geometry)
endif()
if(ROCKLAB_HAVE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lab/CMakeLists.txt)
  add_subdirectory(lab)
endif()
