# The viewer: the one renderer (draw/), shared by the desktop program (app/)
# and the headless `ratchet snapshot`; and the image tests (tests/images,
# added from here so that everything GL-related hangs off one option).
option(RATCHET_BUILD_GL "Build the OpenGL renderer, the desktop viewer, ratchet snapshot and the image tests" ON)
if(NOT RATCHET_BUILD_GL)
  return()
endif()


find_package(PkgConfig REQUIRED)
# libimgui-dev ships pkg-config only (docs/building.md). Its libimgui.a was built with
# the stock imconfig.h: we define nothing IMGUI_* anywhere (docs/building.md §1).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
# GLOBAL: headless/ and tests/images link these too.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)

add_subdirectory(draw)
add_subdirectory(app)
if(RATCHET_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/images ${CMAKE_BINARY_DIR}/tests/images)
endif()
