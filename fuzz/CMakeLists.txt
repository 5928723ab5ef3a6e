# libFuzzer targets for Ratchet's readers of untrusted input: scene text,
# --set overrides, packing files and checkpoints. A project of its own, built
# with clang (libFuzzer ships with clang) under AddressSanitizer + UBSan:
#   CXX=clang++-14 cmake -S fuzz -B build-fuzz -G Ninja && ninja -C build-fuzz
# scripts/fuzz.sh builds and runs them for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(ratchet_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with CXX=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(RATCHET_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
# The engine's version, as the main build defines it: checkpoints carry it.
file(STRINGS "${RATCHET_ROOT}/CMakeLists.txt" _project REGEX "^project\\(ratchet VERSION")
string(REGEX MATCH "VERSION ([0-9.]+)" _ "${_project}")
set(RATCHET_VERSION "${CMAKE_MATCH_1}")

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)

set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The engine without OpenMP: the readers are serial, and libomp is not instrumented.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${RATCHET_ROOT}/engine/src/*.cpp)
# As in engine/CMakeLists.txt: where io/assets.cpp looks for the shipped scenes.
set_source_files_properties(${RATCHET_ROOT}/engine/src/io/assets.cpp PROPERTIES COMPILE_DEFINITIONS
  "RATCHET_INSTALLED_ASSETS=\"../share/ratchet/assets\";RATCHET_SOURCE_ASSETS=\"${RATCHET_ROOT}/assets\"")
add_library(ratchet_engine_fuzz STATIC ${ENGINE_SOURCES})
target_include_directories(ratchet_engine_fuzz PUBLIC ${RATCHET_ROOT}/engine/include ${RATCHET_ROOT}/engine/src)
target_link_libraries(ratchet_engine_fuzz PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(ratchet_engine_fuzz PUBLIC RATCHET_VERSION="${RATCHET_VERSION}")
target_compile_options(ratchet_engine_fuzz PUBLIC ${SAN} -fsanitize=fuzzer-no-link -Wno-unknown-pragmas)
target_link_options(ratchet_engine_fuzz PUBLIC ${SAN})
target_compile_options(ratchet_engine_fuzz PRIVATE -ffp-contract=off)  # as engine/CMakeLists.txt
set_source_files_properties(${RATCHET_ROOT}/engine/src/pair_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")

foreach(target scene override packing checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ratchet_engine_fuzz)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_checkpoint_seeds make_checkpoint_seeds.cpp)
target_link_libraries(make_checkpoint_seeds PRIVATE ratchet_engine_fuzz)
