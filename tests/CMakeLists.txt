# Catch2 v2 (Debian's catch2 package): one object with the test main, compiled once.
find_path(CATCH2_INCLUDE_DIR catch2/catch.hpp REQUIRED)
add_library(sdlc_catch_main OBJECT catch_main.cpp)
target_include_directories(sdlc_catch_main SYSTEM PUBLIC ${CATCH2_INCLUDE_DIR})

# tests/<folder>/*.cpp mirror the source folders; one executable each.
function(sdlc_test_suite folder)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT _srcs)
    return()
  endif()
  set(_exe sdlc_${folder}_tests)
  add_executable(${_exe} ${_srcs} $<TARGET_OBJECTS:sdlc_catch_main>)
  target_include_directories(${_exe} SYSTEM PRIVATE ${CATCH2_INCLUDE_DIR})
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_exe} PRIVATE sdl_compiler sdlc_warnings)
  target_compile_definitions(${_exe} PRIVATE
    SDLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SDLC_SHARED_DIR="${SDLC_SHARED_DIR}")
  # Cases tagged [realdata] read ../shared/realdata (tests/support_realdata.hpp):
  # they run as their own entry, which ctest reports as skipped when the data
  # is absent (and which fails then under CI=true).
  set(_realdata FALSE)
  foreach(_src ${_srcs})
    file(STRINGS ${_src} _hits REGEX "TEST_CASE.*\\[realdata\\]")
    if(_hits)
      set(_realdata TRUE)
    endif()
  endforeach()
  if(_realdata)
    add_test(NAME ${folder} COMMAND ${_exe} --order rand --warn NoAssertions "~[realdata]")
    add_test(NAME ${folder}-realdata COMMAND ${_exe} --order rand --warn NoAssertions "[realdata]")
    set_tests_properties(${folder}-realdata PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "skipped: needs ")
  else()
    add_test(NAME ${folder} COMMAND ${_exe} --order rand --warn NoAssertions)
  endif()
  set_tests_properties(${folder} PROPERTIES TIMEOUT 900)
endfunction()

set(SDLC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "the folder beside the repository that holds realdata/ (absent: the [realdata] tests are skipped)")

foreach(folder runtime grammar passes compiler)
  sdlc_test_suite(${folder})
endforeach()
# The RTSTRUCT tests write their DICOM files with DCMTK, and read them
# through the module sdlc opens (beside build/, found from build/tests/).
target_link_libraries(sdlc_compiler_tests PRIVATE DCMTK::dcmdata DCMTK::oflog DCMTK::ofstd)
add_dependencies(sdlc_compiler_tests sdlc_dicom)

# Golden files: every tests/golden/**/*.sdl runs through sdlc and is compared byte for byte.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME golden
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/run.py
          --sdlc $<TARGET_FILE:sdlc> --root ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set_tests_properties(golden PROPERTIES TIMEOUT 900)

# VTK's own readers on the STL and VTP back ends, where VTK is installed (else skipped).
add_test(NAME vtk-read
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/vtk_read.py $<TARGET_FILE:sdlc>
          ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(vtk-read PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The README's GNU parallel recipe for --all --shard, run as written (skipped without parallel, except under CI).
add_test(NAME shard_recipe
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/shard_recipe_test.py
          --sdlc $<TARGET_FILE:sdlc> --readme ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(shard_recipe PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# sdlc's heap set-up (thresholds, re-execution with the huge-page heap) changes no output byte.
if(SDLC_SANITIZE)
  set(_heap_args --sanitizer-heap)
endif()
add_test(NAME heap_setup
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/heap_setup_test.py --sdlc $<TARGET_FILE:sdlc> ${_heap_args})
set_tests_properties(heap_setup PROPERTIES TIMEOUT 120)
add_test(NAME dicom_module
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/dicom_module_test.py --sdlc $<TARGET_FILE:sdlc>
          --module $<TARGET_FILE:sdlc_dicom>)
set_tests_properties(dicom_module PROPERTIES TIMEOUT 120)
add_test(NAME batch_progress
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/batch_progress_test.py --sdlc $<TARGET_FILE:sdlc>)
set_tests_properties(batch_progress PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# HTML reports in headless Chromium (tests/browser/): needs node, Debian's
# chromium and `npm ci` in tests/browser; exit 77 (skipped) without them, a
# failure under CI=true. With the benchmarks built it also opens the
# 2000 x 400 tube's report.
find_program(SDLC_NODE node)
set(_browser_args --sdlc $<TARGET_FILE:sdlc> --source ${PROJECT_SOURCE_DIR} --shared ${PROJECT_SOURCE_DIR}/../shared
    --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
if(SDLC_BENCH)  # tube_driver is defined later, in bench/
  list(APPEND _browser_args --tube-driver $<TARGET_FILE:tube_driver>)
endif()
if(SDLC_NODE)
  add_test(NAME browser COMMAND ${SDLC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.mjs ${_browser_args})
else()
  add_test(NAME browser COMMAND ${Python3_EXECUTABLE} -c
           "import os, sys; print('SKIP: node is not installed (scripts/install-deps.sh --browser)'); sys.exit(1 if os.environ.get('CI') == 'true' else 77)")
endif()
set_tests_properties(browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
