# The engine's threaded step (its own team of std::threads and atomics,
# engine/src/step_team.h) under ThreadSanitizer: the whole engine built with
# clang -fsanitize=thread as a project of its own. scripts/tsan.sh builds and
# runs it:
#   CXX=clang++-14 cmake -S tests/tsan -B build-tsan -G Ninja && ninja -C build-tsan
cmake_minimum_required(VERSION 3.25)
project(ratchet_tsan LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the TSan build of the threaded step needs clang: configure with CXX=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
get_filename_component(RATCHET_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
file(STRINGS "${RATCHET_ROOT}/CMakeLists.txt" _project REGEX "^project\\(ratchet VERSION")
string(REGEX MATCH "VERSION ([0-9.]+)" _ "${_project}")
set(RATCHET_VERSION "${CMAKE_MATCH_1}")  # before find_package, which resets CMAKE_MATCH_*

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(Threads REQUIRED)

file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${RATCHET_ROOT}/engine/src/*.cpp)
# As in engine/CMakeLists.txt: where io/assets.cpp looks for the shipped scenes.
set_source_files_properties(${RATCHET_ROOT}/engine/src/io/assets.cpp PROPERTIES COMPILE_DEFINITIONS
  "RATCHET_INSTALLED_ASSETS=\"../share/ratchet/assets\";RATCHET_SOURCE_ASSETS=\"${RATCHET_ROOT}/assets\"")
add_library(ratchet_engine_tsan STATIC ${ENGINE_SOURCES})
target_include_directories(ratchet_engine_tsan PUBLIC ${RATCHET_ROOT}/engine/include PRIVATE ${RATCHET_ROOT}/engine/src)
target_link_libraries(ratchet_engine_tsan PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(ratchet_engine_tsan PUBLIC RATCHET_VERSION="${RATCHET_VERSION}")
target_compile_options(ratchet_engine_tsan PUBLIC -fsanitize=thread -fno-omit-frame-pointer)
# As in engine/CMakeLists.txt: the AVX2 pair loop runs here too (the threads' shares use it).
target_compile_options(ratchet_engine_tsan PRIVATE -ffp-contract=off)
set_source_files_properties(${RATCHET_ROOT}/engine/src/pair_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
target_link_options(ratchet_engine_tsan PUBLIC -fsanitize=thread)

add_executable(step_threads_tsan step_threads_tsan.cpp)
target_link_libraries(step_threads_tsan PRIVATE ratchet_engine_tsan)
target_compile_definitions(step_threads_tsan PRIVATE RATCHET_SOURCE_DIR="${RATCHET_ROOT}")
