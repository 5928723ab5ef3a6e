# The engine: physics, protocol, measurements and file formats. No GL, no ImGui.
file(GLOB_RECURSE RATCHET_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ratchet_engine STATIC ${RATCHET_ENGINE_SOURCES})
target_include_directories(ratchet_engine PUBLIC include PRIVATE src)
target_link_libraries(ratchet_engine PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(ratchet_engine PUBLIC RATCHET_VERSION="${PROJECT_VERSION}")
