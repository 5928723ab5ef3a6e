# The engine: physics, protocol, measurements and file formats. No GL, no ImGui.
file(GLOB_RECURSE RATCHET_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ratchet_engine STATIC ${RATCHET_ENGINE_SOURCES})
target_include_directories(ratchet_engine PUBLIC include PRIVATE src)
target_link_libraries(ratchet_engine PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(ratchet_engine PUBLIC RATCHET_VERSION="${PROJECT_VERSION}")
# No fused multiply-adds anywhere in the engine: the AVX2 pair loop must do the
# scalar loop's IEEE operations exactly (bit-identical results whichever runs),
# and results must not depend on the build's target flags.
target_compile_options(ratchet_engine PRIVATE -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # Chosen at run time (cpu_has_avx2()); the rest of the engine stays baseline x86-64.
  set_source_files_properties(src/pair_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
endif()
# The assets (engine/include/ratchet/assets.h): installed beside the program,
# else the source tree it was built from.
include(GNUInstallDirs)
file(RELATIVE_PATH RATCHET_INSTALLED_ASSETS ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/ratchet/assets)
set_source_files_properties(src/io/assets.cpp PROPERTIES COMPILE_DEFINITIONS
  "RATCHET_INSTALLED_ASSETS=\"${RATCHET_INSTALLED_ASSETS}\";RATCHET_SOURCE_ASSETS=\"${PROJECT_SOURCE_DIR}/assets\"")
