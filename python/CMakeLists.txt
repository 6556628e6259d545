# The Python module `sdlc` (sdlc_module.cpp), built into build/python/ so that
# PYTHONPATH=build/python imports it; `cmake --install` puts it in the
# interpreter's site-packages (dist-packages on Debian) under the prefix.
pybind11_add_module(sdlc_python MODULE NO_EXTRAS sdlc_module.cpp)
set_target_properties(sdlc_python PROPERTIES OUTPUT_NAME sdlc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(sdlc_python PRIVATE sdl_compiler sdlc_warnings)
add_dependencies(sdlc_python sdlc_dicom)  # opened from build/ for DICOM input

execute_process(
  COMMAND ${PYTHON_EXECUTABLE} -c
          "import sysconfig; p = sysconfig.get_path('platlib', vars={'base': '/B', 'platbase': '/B'}); print(p[3:].removeprefix('local/'))"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SDLC_PYTHON_INSTALL_DIR ${_site} CACHE PATH "where cmake --install puts the module, under the prefix")
install(TARGETS sdlc_python LIBRARY DESTINATION ${SDLC_PYTHON_INSTALL_DIR})
# The DICOM module beside it, where the module looks for it (compiler/import/dicom_loader.cpp).
install(TARGETS sdlc_dicom LIBRARY DESTINATION ${SDLC_PYTHON_INSTALL_DIR})

if(SDLC_TESTS)
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    add_test(NAME python COMMAND sh -c "echo 'python: SKIPPED: pytest not found for ${PYTHON_EXECUTABLE} (scripts/install-deps.sh installs python3-pytest)'; [ \"$CI\" = true ] && exit 1; exit 77")
    set_tests_properties(python PROPERTIES SKIP_RETURN_CODE 77)
  else()
    add_test(NAME python COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SDLC_BIN=$<TARGET_FILE:sdlc>;SDLC_SOURCE_DIR=${PROJECT_SOURCE_DIR};SDLC_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared;SDLC_BUILD_DIR=${CMAKE_BINARY_DIR};SDLC_CMAKE=${CMAKE_COMMAND};SDLC_PYTHON_SITE=${SDLC_PYTHON_INSTALL_DIR}")
  endif()
endif()
