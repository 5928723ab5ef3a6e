add_executable(ratchet main.cpp run_output.cpp)
target_link_libraries(ratchet PRIVATE ratchet_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ratchet PRIVATE RATCHET_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
