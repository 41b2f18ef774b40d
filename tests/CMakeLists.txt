find_package(GTest REQUIRED)

add_executable(tpdm_tests
  surfaces.cpp
  test_adjacency.cpp
  test_angle.cpp
  test_applications.cpp
  test_ball_geometry.cpp
  test_ball_walk.cpp
  test_batch_command.cpp
  test_calibrate_command.cpp
  test_compare.cpp
  test_compare_command.cpp
  test_components.cpp
  test_curvature_command.cpp
  test_curvature_tensor.cpp
  test_degrade_command.cpp
  test_demo_command.cpp
  test_distortion.cpp
  test_eval_command.cpp
  test_evaluation.cpp
  test_main.cpp
  test_matching.cpp
  test_mesh.cpp
  test_output.cpp
  test_parallel.cpp
  test_psychometric.cpp
  test_quantization_command.cpp
  test_reading.cpp
  test_render.cpp
  test_render_command.cpp
  test_exp_negative.cpp
  test_fmpd.cpp
  msdm2_reference.cpp
  test_msdm2.cpp
  test_pair_structures.cpp
  test_unchanged_balls.cpp
  test_report.cpp
  test_report_command.cpp
  test_roughness.cpp
  test_statistics.cpp
  test_surface_distance.cpp
  test_tensor_distance.cpp
  test_validation.cpp
  test_visit_order.cpp
)
target_link_libraries(tpdm_tests PRIVATE tpdm GTest::gtest_main nlohmann_json::nlohmann_json)
# The tests of internal stages (kernels, the ball walk) include src/'s headers.
target_include_directories(tpdm_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(tpdm_tests PRIVATE
  TPDM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TPDM_REPO_DATA="${PROJECT_SOURCE_DIR}/data"
  TPDM_EXECUTABLE="$<TARGET_FILE:tpdm_cli>")
add_dependencies(tpdm_tests tpdm_cli)
include(GoogleTest)
# A hang is a failure: no test may take more than 5 minutes (sanitizer builds included).
gtest_discover_tests(tpdm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The installed package, used by a program outside this tree (find_package and pkg-config).
add_test(NAME Install.ConsumerBuildsAgainstTheInstalledPackage
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/data/cow.off)
set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 600)
