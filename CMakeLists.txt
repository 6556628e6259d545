cmake_minimum_required(VERSION 3.25)
project(sdlc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(SDLC_WERROR "Treat warnings as errors" OFF)
option(SDLC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SDLC_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SDLC_TESTS "Build the tests" ON)
option(SDLC_BENCH "Build the benchmarks" ON)

find_package(Boost 1.74 REQUIRED)

# The Python module (python/) uses Debian's pybind11 and NumPy, so it is built
# for the first interpreter that imports numpy (python3 on PATH may be
# another one). Its static libraries below must then be position-independent.
if(NOT SDLC_SANITIZE AND NOT SDLC_FUZZ AND NOT DEFINED PYTHON_EXECUTABLE)
  find_program(_sdlc_path_python python3)
  foreach(_py ${_sdlc_path_python} /usr/bin/python3)
    execute_process(COMMAND ${_py} -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(PYTHON_EXECUTABLE ${_py} CACHE FILEPATH "Python for the sdlc module")
      break()
    endif()
  endforeach()
endif()
if(DEFINED PYTHON_EXECUTABLE)
  find_package(pybind11 CONFIG QUIET)
endif()
# AUTO is decided anew at every configure, so installing pybind11 later turns it on.
set(SDLC_PYTHON AUTO CACHE STRING "Build the Python module sdlc (python/): ON, OFF, or AUTO (when pybind11 is found)")
if(SDLC_PYTHON STREQUAL "AUTO")
  set(_sdlc_python ${pybind11_FOUND})
else()
  set(_sdlc_python ${SDLC_PYTHON})
endif()
# The libraries go into the DICOM module and the Python module as well as sdlc.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Every target of the project gets the same warnings; third-party headers are SYSTEM.
add_library(sdlc_warnings INTERFACE)
target_compile_options(sdlc_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict on ordinary std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(sdlc_warnings INTERFACE -Wno-restrict)
endif()
if(SDLC_WERROR)
  target_compile_options(sdlc_warnings INTERFACE -Werror)
endif()
if(SDLC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# Undefined behaviour stops a fuzzing run as a crash would (with an
# artifact), rather than being printed and passed over.
if(SDLC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per top-level folder (its subfolders included); sources are globbed
# so a new pass is one new file.
function(sdlc_library name dir)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE sdlc_warnings)
endfunction()

sdlc_library(sdl_runtime runtime)
target_link_libraries(sdl_runtime PUBLIC Boost::headers fmt::fmt Threads::Threads)
# The tiling kernels exist per instruction set and must agree bitwise: no
# FMA contraction (AVX-512 implies FMA).
set_source_files_properties(runtime/tiling/tiling.cpp runtime/tiling/kernels.cpp runtime/tiling/grid.cpp
                            runtime/tiling/grid_bounds.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

sdlc_library(sdl_grammar grammar)
target_link_libraries(sdl_grammar PUBLIC sdl_runtime)

sdlc_library(sdl_passes passes)
target_link_libraries(sdl_passes PUBLIC sdl_grammar sdl_runtime)

file(GLOB_RECURSE _compiler_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compiler/*.cpp)
list(FILTER _compiler_srcs EXCLUDE REGEX "/compiler/main\\.cpp$|/compiler/import/dicom/")
add_library(sdl_compiler STATIC ${_compiler_srcs})
target_include_directories(sdl_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdl_compiler PUBLIC sdl_passes PRIVATE sdlc_warnings)

# The HTML report's page, viewer and vendored three.js, compiled in as byte
# arrays so the binary writes self-contained reports without the source tree.
set(_report_dir ${CMAKE_CURRENT_SOURCE_DIR}/compiler/report)
set(_report_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
add_custom_command(
  OUTPUT ${_report_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${_report_dir} -DOUT=${_report_cpp} -P ${_report_dir}/embed.cmake
  DEPENDS ${_report_dir}/embed.cmake ${_report_dir}/page.html ${_report_dir}/viewer.css ${_report_dir}/viewer.js
          ${_report_dir}/vendor/three-bundle.min.js
  COMMENT "Embedding the HTML report's page, viewer and three.js")
target_sources(sdl_compiler PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)

# Importers (compiler/import*): DCMTK for DICOM RTSTRUCT, nlohmann-json for
# PyReconstruct and plain JSON; Reconstruct's XML goes through Boost.PropertyTree.
find_package(DCMTK CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(sdl_compiler PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

add_executable(sdlc compiler/main.cpp)
target_link_libraries(sdlc PRIVATE sdl_compiler sdlc_warnings)

# The RTSTRUCT reader is a module beside sdlc, opened on the first DICOM file:
# DCMTK and the libraries it loads took 4 ms of every start
# (compiler/import/dicom/plugin.hpp). Only its entry point is exported; the
# project code it links in stays its own.
add_library(sdlc_dicom MODULE compiler/import/dicom/rtstruct.cpp)
set_target_properties(sdlc_dicom PROPERTIES PREFIX "" OUTPUT_NAME sdlc-dicom
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(sdlc_dicom PRIVATE sdl_compiler DCMTK::dcmdata DCMTK::oflog DCMTK::ofstd sdlc_warnings)
target_link_options(sdlc_dicom PRIVATE -Wl,--exclude-libs,ALL)
add_dependencies(sdlc sdlc_dicom)

if(SDLC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(_sdlc_python)
  add_subdirectory(python)
elseif(SDLC_PYTHON STREQUAL "AUTO" AND SDLC_TESTS AND NOT SDLC_SANITIZE AND NOT SDLC_FUZZ)
  # Said, not silently absent; CI installs pybind11, so there it fails.
  add_test(NAME python COMMAND sh -c "echo 'python: SKIPPED: pybind11 or NumPy not found (scripts/install-deps.sh installs them)'; [ \"$CI\" = true ] && exit 1; exit 77")
  set_tests_properties(python PROPERTIES SKIP_RETURN_CODE 77)
endif()
if(SDLC_BENCH)
  add_subdirectory(bench)
endif()
if(SDLC_FUZZ)
  add_subdirectory(fuzz)
endif()
