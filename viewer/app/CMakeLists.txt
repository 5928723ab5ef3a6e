# ratchet-viewer: GLFW window, ImGui panels, the engine in a worker thread.
# GL comes from glad fed by glfwGetProcAddress (GLFW opens libGL itself), the
# ImGui GLFW backend is the prebuilt one of libimgui.a (it makes no GL call),
# the OpenGL3 backend is ours (ratchet_imgui_gl).
find_package(glfw3 3.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)

add_executable(ratchet-viewer main.cpp app.cpp compare.cpp engine_thread.cpp status.cpp)
target_link_libraries(ratchet-viewer PRIVATE ratchet_draw ratchet_imgui_gl ratchet_engine glfw CLI11::CLI11
                      Threads::Threads)
target_sources(ratchet-viewer PRIVATE ${PROJECT_SOURCE_DIR}/headless/compare_scene.cpp)  # the key's check
# headless/exit_codes.h and cli_args.h: the viewer's errors and exit codes are ratchet's.
target_include_directories(ratchet-viewer PRIVATE ${PROJECT_SOURCE_DIR}/headless)

if(NOT RATCHET_TESTS)
  return()
endif()

# The window test: scripted frames under a virtual X display, from the image
# tests' small checkpoint, running (so the engine thread works while frames
# are drawn), ending in a screenshot.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME viewer.window_under_xvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:ratchet-viewer>
                   ${PROJECT_SOURCE_DIR}/assets/golden/input --run --frames 30 --width 1280 --height 800
                   --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_screenshot.png)
  # Exit status 0 means: a snapshot was shown, 30 frames drawn, the PNG written.
  set_tests_properties(viewer.window_under_xvfb PROPERTIES TIMEOUT 180 LABELS "viewer" FAIL_REGULAR_EXPRESSION "error:")
  # The mouse: the pointer resting on disk 17 of the paused checkpoint raises
  # its tooltip (picking through the view transform, the tooltip text).
  add_test(NAME viewer.hover_tooltip_under_xvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:ratchet-viewer>
                   ${PROJECT_SOURCE_DIR}/assets/golden/input --frames 8 --width 1280 --height 800 --hover-disk 17
                   --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_hover.png)
  set_tests_properties(viewer.hover_tooltip_under_xvfb PROPERTIES TIMEOUT 180 LABELS "viewer"
                       PASS_REGULAR_EXPRESSION "tooltip over disk 17:\ndisk 17 .*f_n = ")
  # The compare preset: the default scene prepared once, run under the classic
  # (A) and the objective (B) law in two engine threads in lock step; 60
  # frames of the pair, then the two runs' phases must be within the lock's slack.
  add_test(NAME viewer.compare_laws_under_xvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:ratchet-viewer> --compare compare_laws
                   --frames 60 --width 1280 --height 800 --timeout 280
                   --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_compare.png)
  set_tests_properties(viewer.compare_laws_under_xvfb PROPERTIES TIMEOUT 420 LABELS "viewer"
                       PASS_REGULAR_EXPRESSION "compare: B contact.tangential=objective, tangential law A/B classic/objective, 1000/1000 disks.* in lock step"
                       FAIL_REGULAR_EXPRESSION "error:|NOT in lock step")
endif()

# The engine thread's commands without a window (plain build).
include(GoogleTest)
add_executable(ratchet_engine_thread_tests tests/test_engine_thread.cpp tests/test_status.cpp engine_thread.cpp status.cpp)
target_link_libraries(ratchet_engine_thread_tests PRIVATE ratchet_draw ratchet_engine GTest::gtest_main
                      Threads::Threads)
target_compile_definitions(ratchet_engine_thread_tests PRIVATE RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ratchet_engine_thread_tests TEST_PREFIX "viewer." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS "viewer")

# The handoff under ThreadSanitizer: header-only primitives, so this small
# program is the only thing built with -fsanitize=thread. (Not with
# RATCHET_SANITIZE: ASan and TSan do not mix.)
if(RATCHET_SANITIZE)
  return()
endif()
add_executable(ratchet_handoff_tsan tests/test_handoff.cpp)
target_compile_options(ratchet_handoff_tsan PRIVATE -fsanitize=thread -g -O1)
target_link_options(ratchet_handoff_tsan PRIVATE -fsanitize=thread)
target_link_libraries(ratchet_handoff_tsan PRIVATE Threads::Threads)
add_test(NAME viewer.handoff_tsan COMMAND ratchet_handoff_tsan)
set_tests_properties(viewer.handoff_tsan PROPERTIES TIMEOUT 300 LABELS "viewer"
                     ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1")
