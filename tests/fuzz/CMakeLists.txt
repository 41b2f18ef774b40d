# libFuzzer targets (TPDM_FUZZ=ON, clang): one per reader family, the CSV
# tables of batch and eval, and the geometry of compare on small meshes.
# scripts/fuzz builds and runs them for a bounded time; seeds in corpus/.
foreach(format off obj ply stl)
  add_executable(fuzz_read_${format} fuzz_read.cpp)
  target_compile_definitions(fuzz_read_${format} PRIVATE TPDM_FUZZ_FORMAT=${format})
  target_link_libraries(fuzz_read_${format} PRIVATE tpdm)
  target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(target table compare)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tpdm)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
