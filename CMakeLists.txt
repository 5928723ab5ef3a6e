cmake_minimum_required(VERSION 3.25)
project(ratchet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RATCHET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RATCHET_TESTS "Build the tests (GoogleTest) and register them with ctest" ON)
option(RATCHET_BUILD_BENCH "Build the benchmark programs (Google Benchmark)" ${RATCHET_TESTS})

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(RATCHET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)  # the parallel step's team (engine/src/step_team.h)
if(RATCHET_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

add_subdirectory(engine)
add_subdirectory(viewer)  # before headless: ratchet snapshot links the renderer
add_subdirectory(headless)

# The Python package `ratchet` (python/, docs/python.md): on by default when
# pybind11 (pybind11-dev) and the Debian python3 with its headers are found;
# off by default under the sanitizers (a sanitized module would need the
# sanitizer runtime loaded before python3 itself).
set(RATCHET_PYTHON_DEFAULT OFF)
if(NOT RATCHET_SANITIZE OR RATCHET_PYTHON)
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
        "The python3 the module is built for (Debian's: its numpy, pandas and pytest)")
  endif()
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 QUIET CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND AND NOT RATCHET_SANITIZE)
    set(RATCHET_PYTHON_DEFAULT ON)
  endif()
endif()
option(RATCHET_PYTHON "Build and install the Python package ratchet (pybind11)" ${RATCHET_PYTHON_DEFAULT})
if(RATCHET_PYTHON)
  if(NOT Python3_FOUND)
    find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)  # says what is missing
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "RATCHET_PYTHON=ON needs pybind11 (Debian: apt-get install pybind11-dev python3-dev), "
                        "or configure with -DRATCHET_PYTHON=OFF")
  endif()
  add_subdirectory(python)
endif()

if(RATCHET_TESTS)
  add_subdirectory(tests)
endif()
if(RATCHET_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# cmake --install BUILD [--prefix DIR]: the programs in bin/, the assets (scenes,
# sweeps, packings) in share/ratchet/assets/ where the programs look for them
# (engine/include/ratchet/assets.h), the docs in share/doc/ratchet/.
include(GNUInstallDirs)
install(TARGETS ratchet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(program ratchet-viewer ratchet-snapshot)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(DIRECTORY assets/scenes assets/sweeps assets/packings
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ratchet/assets)
install(FILES ${CMAKE_BINARY_DIR}/scene.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/ratchet)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} PATTERN "*.in" EXCLUDE)
