# libFuzzer targets: fuzz/fuzz_*.cpp, each an executable (SDLC_FUZZ=ON, clang only).
file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${_fuzzers})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sdl_compiler sdlc_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
