# A program of a user of tpdm, built against an installed copy (the test
# Install.ConsumerBuildsAgainstTheInstalledPackage configures it with
# CMAKE_PREFIX_PATH set to a temporary prefix).
cmake_minimum_required(VERSION 3.20)
project(tpdm_consumer LANGUAGES CXX)
find_package(tpdm 0.2 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE tpdm::tpdm)
