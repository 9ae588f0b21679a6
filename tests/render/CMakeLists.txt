# Render tests: build fixture run directories with VTK's writers, render them off-screen with no
# DISPLAY, check pixels, files read back, video frames (ffprobe). Labels: render; long: extended.
add_library(rocklab_render_testkit STATIC fixture.cpp image.cpp)
target_link_libraries(rocklab_render_testkit PUBLIC rocklab_render)

add_executable(test_render
  test_backend.cpp
  test_frames.cpp
  test_io_export.cpp
  test_series.cpp
  test_cli.cpp
  test_injection_plot.cpp
  ${PROJECT_SOURCE_DIR}/app/cli/cmd_render.cpp
)
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_compile_definitions(test_render PRIVATE ROCKLAB_HAVE_RENDER=1)
target_link_libraries(test_render PRIVATE rocklab_render_testkit CLI11::CLI11 GTest::gtest_main)
# VTK object factories: registered by rocklab_render's own autoinit (render/CMakeLists.txt).
gtest_discover_tests(test_render
  PROPERTIES LABELS render ENVIRONMENT "DISPLAY=" TIMEOUT 120
  DISCOVERY_TIMEOUT 60)

# Frame-time benchmark: 20k and 100k spheres at 1280x720 (label extended; ~1 min).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rocklab_render_testkit GTest::gtest_main)
# A plain add_test: gtest_discover_tests flattens a "render;extended" label list into properties.
add_test(NAME render_bench_extended COMMAND bench_render)
set_tests_properties(render_bench_extended PROPERTIES
  LABELS "render;extended" ENVIRONMENT "DISPLAY=" TIMEOUT 600)

# The engine's own fluid snapshots through `rocklab render --field pressure` (links the engine:
# a test may; render/ itself never does).
add_executable(test_render_fluid test_fluid_render.cpp ${PROJECT_SOURCE_DIR}/app/cli/cmd_render.cpp)
target_include_directories(test_render_fluid PRIVATE ${PROJECT_SOURCE_DIR}/app
                                                     ${PROJECT_SOURCE_DIR}/tests/engine)
target_compile_definitions(test_render_fluid PRIVATE ROCKLAB_HAVE_RENDER=1)
target_link_libraries(test_render_fluid PRIVATE rocklab_render_testkit rocklab_engine CLI11::CLI11
                                                GTest::gtest_main)
gtest_discover_tests(test_render_fluid
  PROPERTIES LABELS render ENVIRONMENT "DISPLAY=" TIMEOUT 120
  DISCOVERY_TIMEOUT 60)
