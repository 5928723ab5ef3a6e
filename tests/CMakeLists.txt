include(GoogleTest)
# The gtests by layer, a binary each: the engine (every tests/*.cpp not
# listed below), the ratchet command driven as a user does (cli), and the
# bits a scene gives (determinism: thread counts alike, the shipped scenes'
# golden state hashes). The scripts below that drive the command (schema,
# VTK read-back, errors) are cli too. Render and viewer tests: tests/images/
# (label images), viewer/app/ (label viewer).
set(RATCHET_CLI_TEST_SOURCES test_cli.cpp test_cli_input.cpp test_compare.cpp test_sweep.cpp test_vortex_cmd.cpp)
set(RATCHET_DETERMINISM_TEST_SOURCES test_determinism.cpp test_state_hash.cpp)
file(GLOB RATCHET_ENGINE_TEST_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RATCHET_ENGINE_TEST_SOURCES ${RATCHET_CLI_TEST_SOURCES} ${RATCHET_DETERMINISM_TEST_SOURCES})
# Passive OpenMP waits: a thread spinning at a barrier for one the shared CI
# cores have descheduled made the threaded tests 10x slower (results do not
# depend on it).
foreach(layer engine cli determinism)
  string(TOUPPER ${layer} LAYER)
  if(layer STREQUAL "engine")
    set(target ratchet_tests)
  else()
    set(target ratchet_${layer}_tests)
  endif()
  add_executable(${target} ${RATCHET_${LAYER}_TEST_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  target_link_libraries(${target} PRIVATE ratchet_engine GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RATCHET_CLI="$<TARGET_FILE:ratchet>")
  add_dependencies(${target} ratchet)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${layer}
                       ENVIRONMENT OMP_WAIT_POLICY=passive)
endforeach()

# A single-node Slurm on localhost runs a tiny sweep through sbatch (tests/slurm/slurm_sweep.sh).
add_test(NAME slurm_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep.sh $<TARGET_FILE:ratchet>)
set_tests_properties(slurm_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS slurm RUN_SERIAL TRUE)
# Crash and full-disk behaviour of the ratchet CLI (tests/faults/*.sh): random
# SIGKILLs with resumes, fault points between a row and its checkpoint,
# unwritable directories, /dev/full and a tiny tmpfs.
foreach(fault kill_resume bad_output)
  add_test(NAME faults_${fault}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults/${fault}.sh $<TARGET_FILE:ratchet>
                   ${CMAKE_CURRENT_BINARY_DIR}/faults_${fault})
  set_tests_properties(faults_${fault} PROPERTIES TIMEOUT 300 LABELS faults)
endforeach()
# The docs: the pandas example of docs/outputs.md runs on a fresh run
# (tests/docs/outputs_example.sh), and every file, anchor, scene, subcommand
# and flag the docs name exists (tests/docs/check_docs.py).
add_test(NAME docs_outputs_example
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/outputs_example.sh $<TARGET_FILE:ratchet>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_outputs_example)
set_tests_properties(docs_outputs_example PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS docs)
find_program(RATCHET_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME docs_check
         COMMAND ${RATCHET_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:ratchet>)
set_tests_properties(docs_check PROPERTIES TIMEOUT 120 LABELS docs)

# Tests written in Python against the installed Debian python3 (its packages:
# python3-jsonschema, python3-vtk9; scripts/setup.sh installs them).
find_program(RATCHET_SYSTEM_PYTHON python3)
# The scene's JSON Schema against the parser, the shipped scenes and sweeps.
add_test(NAME scene_schema COMMAND ${RATCHET_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/scene_schema.py
                                   $<TARGET_FILE:ratchet> ${PROJECT_SOURCE_DIR})
set_tests_properties(scene_schema PROPERTIES TIMEOUT 120 LABELS cli)
# The reproduction scripts (scripts/vortex_lifetimes.py, window_halves.py, ensemble_stats.py,
# branch_windows.py, stiffness_table.py) on run directories with known contents.
add_test(NAME analysis_scripts COMMAND ${RATCHET_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/analysis_scripts.py
                                       ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/analysis_scripts)
set_tests_properties(analysis_scripts PROPERTIES TIMEOUT 120 LABELS docs)
# scripts/branch_sweep.sh on a tiny sweep (tests/tools/branch_sweep.sh).
add_test(NAME branch_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/branch_sweep.sh $<TARGET_FILE:ratchet>
                                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/branch_sweep)
set_tests_properties(branch_sweep PROPERTIES TIMEOUT 300 LABELS cli)
# cmake --install of a build without tests, the sources deleted, the prefix
# moved, `ratchet run two_disks` from another directory (a few minutes: it builds).
add_test(NAME install_tree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_tree.sh ${PROJECT_SOURCE_DIR}
                                   ${CMAKE_CURRENT_BINARY_DIR}/install_tree)
set_tests_properties(install_tree PROPERTIES TIMEOUT 1500 LABELS install)
# A run's VTK files (binary and ASCII), its .pvd, and summary.json's units, read back by VTK.
add_test(NAME vtk_readback COMMAND ${RATCHET_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/vtk_readback.py
                                   $<TARGET_FILE:ratchet> ${CMAKE_CURRENT_BINARY_DIR}/vtk_readback)
set_tests_properties(vtk_readback PROPERTIES TIMEOUT 300 LABELS cli)
# One bad input, one message and exit code across run, resume, check, snapshot, vortex and the viewer.
if(TARGET ratchet-viewer)
  set(RATCHET_VIEWER_FOR_TESTS $<TARGET_FILE:ratchet-viewer>)
else()
  set(RATCHET_VIEWER_FOR_TESTS -)
endif()
add_test(NAME errors_agree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/errors_agree.sh $<TARGET_FILE:ratchet>
                                   ${RATCHET_VIEWER_FOR_TESTS} ${CMAKE_CURRENT_BINARY_DIR}/errors_agree)
set_tests_properties(errors_agree PROPERTIES TIMEOUT 300 LABELS cli ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
# The Python package (python/, docs/python.md) under pytest, against the
# ratchet program: the same files bit for bit, the CLI's messages, the arrays
# against checkpoints, the GIL released, pictures pixel for pixel; and the
# example of examples/ (a small sweep over delta_sigma, its figure without a display).
if(TARGET ratchet_python)
  set(RATCHET_PYTHON_TEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "RATCHET_CLI=$<TARGET_FILE:ratchet>"
      "MPLBACKEND=Agg" "OMP_WAIT_POLICY=passive")
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_module
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 LABELS python ENVIRONMENT "${RATCHET_PYTHON_TEST_ENV}"
                       ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
  add_test(NAME python_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/rate_vs_delta_sigma.py --quick
                   --out ${CMAKE_CURRENT_BINARY_DIR}/python_example)
  set_tests_properties(python_example PROPERTIES TIMEOUT 300 LABELS python ENVIRONMENT "${RATCHET_PYTHON_TEST_ENV}"
                       ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
endif()
