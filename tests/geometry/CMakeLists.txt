# Geometry layer tests (GoogleTest). Long ones carry the ctest label `extended`:
#   ctest -L geometry -LE extended     (default, fast)
#   ctest -L extended                  (the long ones)
add_executable(test_geometry
  test_basis.cpp
  test_mesh.cpp
  test_sh_fit.cpp
  test_fill.cpp
  test_stone.cpp
  test_io.cpp
)
target_link_libraries(test_geometry PRIVATE rocklab_geometry GTest::gtest_main)
target_compile_definitions(test_geometry PRIVATE ROCKLAB_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
# Fast tests: everything except the Extended* suites.
gtest_discover_tests(test_geometry
  TEST_FILTER "-Extended*"
  PROPERTIES LABELS geometry)
gtest_discover_tests(test_geometry
  TEST_FILTER "Extended*"
  TEST_PREFIX "extended."
  PROPERTIES LABELS "geometry;extended")
