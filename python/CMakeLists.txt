# The Python module: tpdm._tpdm (pybind11, linking the same static library)
# and the package around it, assembled in build/python/tpdm/. scripts/setup
# makes it importable (a tpdm.pth in the interpreters' site-packages).
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation of this thin layer (the library is built as everything else).
pybind11_add_module(tpdm_python NO_EXTRAS tpdm_module.cpp)
set_target_properties(tpdm_python PROPERTIES OUTPUT_NAME _tpdm LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/tpdm)
target_link_libraries(tpdm_python PRIVATE tpdm)
target_compile_options(tpdm_python PRIVATE -Wall -Wextra)

set(TPDM_PYTHON_FILES __init__.py __main__.py _errors.py _meshes.py _dask.py)
foreach(f ${TPDM_PYTHON_FILES})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/tpdm/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/tpdm/${f} ${PROJECT_BINARY_DIR}/python/tpdm/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tpdm/${f})
  list(APPEND TPDM_PYTHON_OUTPUTS ${PROJECT_BINARY_DIR}/python/tpdm/${f})
endforeach()
add_custom_target(tpdm_python_files ALL DEPENDS ${TPDM_PYTHON_OUTPUTS})
add_dependencies(tpdm_python tpdm_python_files)
