# Image tests of the renderer (added from viewer/CMakeLists.txt, so they exist
# exactly when RATCHET_BUILD_GL is on). Everything renders through OSMesa with
# DISPLAY unset: no X server is involved.
#   ratchet_image_tests  goldens (assets/golden, see manifest.txt; regenerate
#                        with scripts/regen_goldens.sh), pixel semantics (a disk
#                        where it is, gaps empty, sliding contacts red, the loop
#                        where its data are, vortex arrows at the centres), the
#                        geometry functions, the snapshot command's errors, and
#                        the frames of `ratchet run --snapshot-every`.
include(GoogleTest)
add_executable(ratchet_image_tests
  image_util.cpp
  test_geometry.cpp
  test_golden.cpp
  test_semantics.cpp
  test_semantics_more.cpp
  test_vortex_view.cpp
  test_snapshot_cli.cpp
  test_run_frames.cpp
  test_compare_view.cpp)
target_link_libraries(ratchet_image_tests PRIVATE ratchet_headless_render ratchet_engine PkgConfig::STB
                      GTest::gtest_main)
target_compile_definitions(ratchet_image_tests PRIVATE
  RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RATCHET_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out"
  RATCHET_SNAPSHOT_CLI="$<TARGET_FILE:ratchet-snapshot>"
  RATCHET_CLI="$<TARGET_FILE:ratchet>")
add_dependencies(ratchet_image_tests ratchet-snapshot ratchet)
gtest_discover_tests(ratchet_image_tests
  TEST_PREFIX "images."
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS "images")
