# Google Benchmark programs (see docs/performance.md)

# The scene view's frame time by layer on OSMesa (plain timing program, not
# Google Benchmark: it needs a GL context and a checkpoint). GL builds only.
if(TARGET ratchet_headless_render)
  add_executable(ratchet-render-bench render_bench.cpp)
  target_link_libraries(ratchet-render-bench PRIVATE ratchet_headless_render ratchet_engine CLI11::CLI11)
endif()

# Soak: invariants over a long cyclic run (bench/soak.sh: 1000 cycles); a short
# variant runs in ctest.
add_executable(ratchet-soak soak.cpp)
target_link_libraries(ratchet-soak PRIVATE ratchet_engine)
add_test(NAME soak_short COMMAND ratchet-soak --cycles 20 --t0 300)
set_tests_properties(soak_short PROPERTIES TIMEOUT 300 LABELS "soak")

# The cost of each optional measurement when on, and that it is nothing when
# off (bench/features.sh prints the ratios).
add_executable(ratchet-features-bench features_bench.cpp)
target_link_libraries(ratchet-features-bench PRIVATE ratchet_engine benchmark::benchmark)
target_compile_definitions(ratchet-features-bench PRIVATE RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The measurements of docs/accuracy.md (scripts/accuracy.sh runs it). Uses the
# engine's internals (World, the lens formulas) as the tests do.
add_executable(ratchet-accuracy accuracy.cpp)
target_include_directories(ratchet-accuracy PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(ratchet-accuracy PRIVATE ratchet_engine CLI11::CLI11)

# The parallel step's team against OpenMP: cost of a run and of a barrier
# (engine/src/step_team.h, docs/performance.md "Threads").
add_executable(ratchet-team-barriers team_barriers.cpp)
target_include_directories(ratchet-team-barriers PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(ratchet-team-barriers PRIVATE ratchet_engine)
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(ratchet-team-barriers PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(ratchet-team-barriers PRIVATE RATCHET_HAVE_OPENMP)
endif()

# Do the two cores share a physical core or its caches? Register-only FMA,
# an L2-sized and a DRAM-sized sum, each alone and on both cores at once
# (bench/core_probe.sh prints it beside the engine's own probe).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_executable(ratchet-core-share core_share.cpp)
  target_link_libraries(ratchet-core-share PRIVATE Threads::Threads)
endif()
