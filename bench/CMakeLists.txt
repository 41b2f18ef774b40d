# The stage-by-stage benchmark (not a test: CI does not run it). Its meshes
# come from the test suite's surface generators.
add_executable(tpdm_bench bench_tpdm.cpp bumpy_torus.cpp ${PROJECT_SOURCE_DIR}/tests/surfaces.cpp)
target_include_directories(tpdm_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tpdm_bench PRIVATE tpdm nlohmann_json::nlohmann_json)

# An experiment for the ball walk (docs/performance.md, twelfth session): not a benchmark section.
add_executable(tpdm_patch_walk_experiment patch_walk_experiment.cpp bumpy_torus.cpp ${PROJECT_SOURCE_DIR}/tests/surfaces.cpp)
target_include_directories(tpdm_patch_walk_experiment PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tpdm_patch_walk_experiment PRIVATE tpdm OpenMP::OpenMP_CXX)
