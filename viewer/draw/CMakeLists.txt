# ratchet_gl: a glad GL 3.3 core loader, generated at build time (never
# committed) and initialised from a getProcAddress the caller provides, so the
# same GL code runs under GLFW (glfwGetProcAddress) and OSMesa
# (OSMesaGetProcAddress). No binary of ours links libGL or libOSMesa for the
# gl* symbols, which avoids the silent symbol clash of docs/building.md §3.
find_program(GLAD_EXECUTABLE glad PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)  # python3-glad, not a pyenv one
set(RATCHET_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${RATCHET_GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=3.3 --extensions= --out-path ${RATCHET_GLAD_DIR}
          c --header-only
  COMMENT "Generating the GL 3.3 core loader with glad"
  VERBATIM)
add_custom_target(ratchet_glad_generate DEPENDS ${RATCHET_GLAD_DIR}/include/glad/gl.h)

add_library(ratchet_gl STATIC src/gl_loader.cpp)
add_dependencies(ratchet_gl ratchet_glad_generate)
# SYSTEM: the generated code is not ours to keep warning-free.
target_include_directories(ratchet_gl SYSTEM PUBLIC ${RATCHET_GLAD_DIR}/include)
target_include_directories(ratchet_gl PUBLIC include)
target_link_libraries(ratchet_gl PUBLIC ${CMAKE_DL_LIBS})

# The ImGui OpenGL3 backend compiled from the system source, unmodified, on our
# loader (docs/building.md §2: the prebuilt one in libimgui.a loads libGL.so.1 and fails
# under OSMesa). Our object defines every ImGui_ImplOpenGL3_* symbol, so the
# archive's copy is never pulled in.
set(RATCHET_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(ratchet_imgui_gl STATIC ${RATCHET_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
add_dependencies(ratchet_imgui_gl ratchet_glad_generate)
target_compile_definitions(ratchet_imgui_gl PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(ratchet_imgui_gl PRIVATE -w -include glad/gl.h)
target_include_directories(ratchet_imgui_gl SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(ratchet_imgui_gl PUBLIC ratchet_gl PkgConfig::IMGUI)

# ratchet_draw: the renderer (disks, contacts, vortex arrows, walls, view
# transform) and the ImDrawList plots. Draws a Snapshot; owns no model state.
add_library(ratchet_draw STATIC
  src/colormap.cpp
  src/geometry.cpp
  src/renderer.cpp
  src/plots.cpp
  src/ratchet_layer.cpp
  src/png.cpp
  src/overlay.cpp
  src/view.cpp)
target_include_directories(ratchet_draw PUBLIC include)
target_link_libraries(ratchet_draw PUBLIC ratchet_engine ratchet_gl PkgConfig::IMGUI PRIVATE PkgConfig::STB)
