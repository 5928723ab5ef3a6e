add_executable(ratchet main.cpp compare.cpp run_output.cpp run_vortex.cpp sweep.cpp report.cpp report_svg.cpp
               vortex_cmd.cpp)
target_link_libraries(ratchet PRIVATE ratchet_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
# The scene's JSON Schema as a file (installed beside the assets): what `ratchet schema` prints.
add_custom_command(TARGET ratchet POST_BUILD COMMAND ratchet schema --out ${CMAKE_BINARY_DIR}/scene.schema.json
                   VERBATIM)

# ratchet snapshot: OSMesa context (libOSMesa opened at run time), offscreen
# composition of the views with the viewer's renderer, PNG output.
if(RATCHET_BUILD_GL)
  add_library(ratchet_headless_render STATIC osmesa_context.cpp snapshot_render.cpp snapshot_cmd.cpp run_frames.cpp
            report_figures.cpp snapshot_compare.cpp compare_scene.cpp)
  target_include_directories(ratchet_headless_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  # Only the headers of OSMesa (GL/osmesa.h): the library itself is dlopen()ed.
  target_link_libraries(ratchet_headless_render PUBLIC ratchet_draw ratchet_imgui_gl PRIVATE ratchet_engine
                        PkgConfig::STB CLI11::CLI11 ${CMAKE_DL_LIBS})
  target_link_libraries(ratchet PRIVATE ratchet_headless_render)
  target_compile_definitions(ratchet PRIVATE RATCHET_HAVE_SNAPSHOT)
  add_executable(ratchet-snapshot snapshot_tool.cpp)
  target_link_libraries(ratchet-snapshot PRIVATE ratchet_headless_render)
else()
  target_sources(ratchet PRIVATE compare_scene.cpp)  # in the renderer's library otherwise (snapshot --compare)
endif()
