cmake_minimum_required(VERSION 3.25)
project(tpdm VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TPDM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TPDM_BUILD_BENCH "Build the benchmark program" ON)
option(TPDM_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(TPDM_FUZZ "Build the libFuzzer targets with clang (scripts/fuzz)" OFF)
set(TPDM_SANITIZE "" CACHE STRING "Build with sanitizers: address (AddressSanitizer and UBSan) or thread (ThreadSanitizer)")

# Sanitizer builds (scripts/test --sanitize, --race) and fuzz targets
# (scripts/fuzz) instrument every target alike.
if(TPDM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(TPDM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TPDM_SANITIZE STREQUAL "")
  message(FATAL_ERROR "TPDM_SANITIZE must be address or thread")
endif()
if(TPDM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package (see scripts/setup); nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(FastFloat REQUIRED)
find_package(OpenMP REQUIRED)
find_package(meshoptimizer REQUIRED)

add_library(tpdm
  src/error.cpp
  src/mesh.cpp
  src/weld.cpp
  src/reading.cpp
  src/read_off.cpp
  src/read_obj.cpp
  src/read_ply.cpp
  src/read_stl.cpp
  src/writing.cpp
  src/output.cpp
  src/adjacency.cpp
  src/ball_geometry.cpp
  src/ball_walk.cpp
  src/ball_share.cpp
  src/curvature_tensor.cpp
  src/unchanged_balls.cpp
  src/visit_order.cpp
  src/matching.cpp
  src/box_tree.cpp
  src/roughness.cpp
  src/tensor_distance.cpp
  src/pooling.cpp
  src/statistics.cpp
  src/psychometric.cpp
  src/components.cpp
  src/compare.cpp
  src/colormap.cpp
  src/distance_map.cpp
  src/fmpd.cpp
  src/fmpd_roughness.cpp
  src/exp_negative.cpp
  src/msdm2.cpp
  src/pair_structures.cpp
  src/msdm2_curvature.cpp
  src/msdm2_statistics.cpp
  src/render.cpp
  src/report.cpp
  src/distortion.cpp
  src/smoothing.cpp
  src/quantization.cpp
  src/simplification.cpp
  src/applications.cpp
  src/surface_distance.cpp
  src/validation.cpp
  src/metrics.cpp
  src/csv.cpp
  src/batch.cpp
  src/evaluation.cpp
  src/records.cpp
  src/parallel.cpp
  src/huge_pages.cpp
  src/memory_check.cpp
  src/scaling.cpp
)
# The report pages' own code, embedded in the library (cmake/embed_report.cmake).
include(cmake/embed_report.cmake)
target_include_directories(tpdm PRIVATE ${TPDM_GENERATED_DIR})
include(GNUInstallDirs)
target_include_directories(tpdm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tpdm PUBLIC cxx_std_20)
# Position-independent: the Python module links the same static library.
set_target_properties(tpdm PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Header-only dependencies are used inside the library only (BUILD_INTERFACE:
# nothing of them is asked of a program that links the installed library).
target_link_libraries(tpdm
  PUBLIC Eigen3::Eigen
  PRIVATE embree OpenMP::OpenMP_CXX meshoptimizer::meshoptimizer
          $<BUILD_INTERFACE:FastFloat::fast_float> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_definitions(tpdm PRIVATE TPDM_VERSION="${PROJECT_VERSION}")
target_include_directories(tpdm PRIVATE ${EMBREE_INCLUDE_DIRS})
# errno is never read: sqrt compiles to one instruction; floating-point traps are
# never enabled: selections without branches vectorise. Neither changes a value.
# No fused multiply-adds, even in the AVX-512 clones (whose ISA has them): every
# clone of a kernel gives the bits of the scalar code.
target_compile_options(tpdm PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno -fno-trapping-math -ffp-contract=off)

add_executable(tpdm_cli
  apps/main.cpp
  apps/cli.cpp
  apps/pair_jobs.cpp
  apps/compare_command.cpp
  apps/curvature_command.cpp
  apps/degrade_command.cpp
  apps/quantization_command.cpp
  apps/calibrate_command.cpp
  apps/batch_command.cpp
  apps/eval_command.cpp
  apps/render_command.cpp
  apps/demo_command.cpp
)
set_target_properties(tpdm_cli PROPERTIES OUTPUT_NAME tpdm)
target_link_libraries(tpdm_cli PRIVATE tpdm CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(tpdm_cli PRIVATE -Wall -Wextra)
target_compile_definitions(tpdm_cli PRIVATE TPDM_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# cmake --install: headers, the library, the command, a CMake package
# (find_package(tpdm): tpdm::tpdm) and a pkg-config file.
include(CMakePackageConfigHelpers)
install(TARGETS tpdm EXPORT tpdmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tpdm_cli EXPORT tpdmTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/tpdm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES data/bimba.off data/SOURCES.md DESTINATION ${CMAKE_INSTALL_DATADIR}/tpdm)
install(EXPORT tpdmTargets NAMESPACE tpdm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tpdm)
configure_package_config_file(cmake/tpdmConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tpdmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tpdm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tpdmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tpdmConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tpdmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tpdm)
file(RELATIVE_PATH TPDM_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/tpdm.pc.in ${CMAKE_CURRENT_BINARY_DIR}/tpdm.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tpdm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(TPDM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TPDM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TPDM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TPDM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
