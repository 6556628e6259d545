#include <iostream>

#include "compiler/driver.hpp"
#include "compiler/heap_setup.hpp"

int main(int argc, char** argv) {
  sdl::reexec_with_huge_pages(argc, argv);
  return sdl::run_driver({argv + 1, argv + argc}, std::cin, std::cout, std::cerr);
}
