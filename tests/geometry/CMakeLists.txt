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
# The long suites as one ctest entry (gtest_discover_tests cannot give a test two labels).
add_test(NAME geometry.extended COMMAND test_geometry --gtest_filter=Extended*)
set_tests_properties(geometry.extended PROPERTIES LABELS "geometry;extended")
