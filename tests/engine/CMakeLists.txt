add_executable(test_engine
  test_contact_linear.cpp
  test_walls.cpp
  test_mesh_wall.cpp
  test_bonds.cpp
  test_clumps.cpp
  test_neighbour_list.cpp
  test_simulation.cpp
  test_deactivation.cpp
  test_scenario.cpp
  test_verify_samples.cpp
  test_energy_switch.cpp
)
target_link_libraries(test_engine PRIVATE rocklab_engine rocklab_scenario GTest::gtest_main)
target_compile_definitions(test_engine PRIVATE ROCKLAB_SAMPLES="${PROJECT_SOURCE_DIR}/samples"
                                                ROCKLAB_BIN="$<TARGET_FILE:rocklab>")
gtest_discover_tests(test_engine PROPERTIES LABELS engine DISCOVERY_TIMEOUT 60)
if(ROCKLAB_HAVE_RENDER)
  target_compile_definitions(test_engine PRIVATE ROCKLAB_HAVE_RENDER=1)
endif()

# Numerical-stability stress tests: fast ones in the default suite (label engine), the long
# ones (10^6-step undamped runs, larger stress scenes) under the `extended` label.
add_executable(test_stability test_stability.cpp)
target_link_libraries(test_stability PRIVATE rocklab_engine GTest::gtest_main)
gtest_discover_tests(test_stability PROPERTIES LABELS engine DISCOVERY_TIMEOUT 60)
add_executable(test_stability_extended test_stability_extended.cpp)
target_link_libraries(test_stability_extended PRIVATE rocklab_engine GTest::gtest_main)
gtest_discover_tests(test_stability_extended PROPERTIES LABELS extended DISCOVERY_TIMEOUT 60)

# The fluid network (engine/fluid): analytic checks, seconds in all.
add_executable(test_fluid test_fluid.cpp)
target_link_libraries(test_fluid PRIVATE rocklab_engine GTest::gtest_main)
gtest_discover_tests(test_fluid PROPERTIES LABELS engine DISCOVERY_TIMEOUT 60)
