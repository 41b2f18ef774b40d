# The stage-by-stage benchmark (not a test: CI does not run it).
add_executable(tpdm_bench bench_tpdm.cpp bumpy_torus.cpp)
target_link_libraries(tpdm_bench PRIVATE tpdm nlohmann_json::nlohmann_json)
