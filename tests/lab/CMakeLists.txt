# The cohesive rock lab (ch. I): bond models, calibration, specimens, triaxial tests.
# Tests named Extended* take minutes and carry the `extended` label (ctest -LE extended skips).
add_executable(test_lab
  test_bond_models.cpp
  test_specimen.cpp
  test_triaxial.cpp
  test_triaxial_scenario.cpp
)
target_link_libraries(test_lab PRIVATE rocklab_engine rocklab_scenario GTest::gtest_main)
target_compile_definitions(test_lab PRIVATE ROCKLAB_SAMPLES="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(test_lab PROPERTIES LABELS lab DISCOVERY_TIMEOUT 60)
