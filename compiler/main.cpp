#include <iostream>

#include "compiler/driver.hpp"

int main(int argc, char** argv) { return sdl::run_driver({argv + 1, argv + argc}, std::cin, std::cout, std::cerr); }
