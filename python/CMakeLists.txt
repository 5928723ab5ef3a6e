# The Python package `ratchet` (docs/python.md): python/ratchet/*.py and the
# compiled core _ratchet (module.cpp). It links the engine and, with
# RATCHET_BUILD_GL, the renderer of `ratchet snapshot` (OSMesa, opened at run
# time: no libGL enters the module, docs/building.md §3), and compiles the
# CLI's run-directory writer (headless/run_output.cpp, run_vortex.cpp) so that
# a run from Python writes the same files, bit for bit.
#
# The static libraries it links are compiled position-independent (-fPIC)
# when this package is built, as a shared module needs; with
# -fno-semantic-interposition the code the programs get from them is that of
# Debian's default -fPIE: the same operations (and -ffp-contract=off in the
# engine), so the same results bit for bit.
include(GNUInstallDirs)
set(RATCHET_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR})  # build/python: PYTHONPATH for the tests
pybind11_add_module(ratchet_python MODULE NO_EXTRAS module.cpp ${PROJECT_SOURCE_DIR}/headless/run_output.cpp
                    ${PROJECT_SOURCE_DIR}/headless/run_vortex.cpp)
set_target_properties(ratchet_python PROPERTIES OUTPUT_NAME _ratchet
                      LIBRARY_OUTPUT_DIRECTORY ${RATCHET_PYTHON_BUILD_DIR}/ratchet)
target_include_directories(ratchet_python PRIVATE ${PROJECT_SOURCE_DIR}/headless)
target_link_libraries(ratchet_python PRIVATE ratchet_engine nlohmann_json::nlohmann_json)
# Nothing of the static libraries is exported from the module.
target_link_options(ratchet_python PRIVATE -Wl,--exclude-libs,ALL)
set(RATCHET_PIC_LIBRARIES ratchet_engine)
if(RATCHET_BUILD_GL)
  list(APPEND RATCHET_PIC_LIBRARIES ratchet_headless_render ratchet_draw ratchet_gl ratchet_imgui_gl)
endif()
foreach(lib ${RATCHET_PIC_LIBRARIES})
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
# pybind11's headers are not ours to keep free of -Wshadow and -Wconversion warnings.
target_compile_options(ratchet_python PRIVATE -Wno-shadow -Wno-conversion)
if(RATCHET_BUILD_GL)
  target_link_libraries(ratchet_python PRIVATE ratchet_headless_render)
  target_compile_definitions(ratchet_python PRIVATE RATCHET_PYTHON_RENDER)
endif()

# The pure-Python part, copied beside the module in the build tree.
file(GLOB RATCHET_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ratchet/*.py)
set(RATCHET_PYTHON_COPIES)
foreach(src ${RATCHET_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${RATCHET_PYTHON_BUILD_DIR}/ratchet/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${RATCHET_PYTHON_BUILD_DIR}/ratchet/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND RATCHET_PYTHON_COPIES ${RATCHET_PYTHON_BUILD_DIR}/ratchet/${name})
endforeach()
# The units of the scene keys, from the tables of docs/scenes.md (read_sweep's columns).
add_custom_command(OUTPUT ${RATCHET_PYTHON_BUILD_DIR}/ratchet/_scene_units.py
                   COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scene_units.py
                           ${PROJECT_SOURCE_DIR}/docs/scenes.md ${RATCHET_PYTHON_BUILD_DIR}/ratchet/_scene_units.py
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene_units.py ${PROJECT_SOURCE_DIR}/docs/scenes.md VERBATIM)
# Where the installed package finds the shipped scenes: share/ratchet/assets
# relative to the installed package (the build tree's module uses assets_dir()).
set(RATCHET_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python package ratchet, relative to the prefix")
file(RELATIVE_PATH RATCHET_PYTHON_ASSETS_REL ${CMAKE_INSTALL_PREFIX}/${RATCHET_PYTHON_INSTALL_DIR}/ratchet
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/ratchet/assets)
file(WRITE ${RATCHET_PYTHON_BUILD_DIR}/ratchet/_layout.py
     "# Written by CMake: the build tree's package uses the engine's assets_dir().\nASSETS_RELATIVE = None\n")
file(WRITE ${RATCHET_PYTHON_BUILD_DIR}/install/_layout.py
     "# Written by CMake for the installed package: the shipped scenes relative to it.\n"
     "ASSETS_RELATIVE = \"${RATCHET_PYTHON_ASSETS_REL}\"\n")
add_custom_target(ratchet_python_files ALL DEPENDS ${RATCHET_PYTHON_COPIES}
                  ${RATCHET_PYTHON_BUILD_DIR}/ratchet/_scene_units.py)
add_dependencies(ratchet_python ratchet_python_files)

install(TARGETS ratchet_python LIBRARY DESTINATION ${RATCHET_PYTHON_INSTALL_DIR}/ratchet)
install(FILES ${RATCHET_PYTHON_SOURCES} ${RATCHET_PYTHON_BUILD_DIR}/ratchet/_scene_units.py
              ${RATCHET_PYTHON_BUILD_DIR}/install/_layout.py
        DESTINATION ${RATCHET_PYTHON_INSTALL_DIR}/ratchet)
