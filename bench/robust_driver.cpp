// Robustness over generated stacks (tests/support_random_stacks.hpp): compiles
// N random plausible stacks and counts what a user would see: a checked mesh,
// an input error (by code), a mesh the checker rejected, an internal error.
//   robust_driver [--cases N] [--first SEED] [--infer name|auto] [--repair auto|none] [--show]
//   robust_driver --sdl SEED      print one case's SDL, to compile it with sdlc
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "tests/support_random_stacks.hpp"

int main(int argc, char** argv) {
  std::uint32_t cases = 1000, first = 1;
  std::string infer = "auto", repair = "auto";
  bool show = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--cases") cases = static_cast<std::uint32_t>(std::stoul(value()));
    else if (a == "--first") first = static_cast<std::uint32_t>(std::stoul(value()));
    else if (a == "--infer") infer = value();
    else if (a == "--repair") repair = value();
    else if (a == "--show") show = true;
    else if (a == "--sdl") {
      std::cout << sdl::test::random_stack(static_cast<std::uint32_t>(std::stoul(value()))).sdl;
      return 0;
    }
    else {
      std::cerr << "usage: robust_driver [--cases N] [--first SEED] [--infer name|auto] [--repair auto|none] [--show]\n";
      return 2;
    }
  }
  sdl::CompileOptions options;
  options.threads = 1;
  options.infer = *sdl::infer_method_from_name(infer);
  options.repair = repair == "auto" ? sdl::RepairMode::Auto : sdl::RepairMode::None;
  std::map<std::string, std::size_t> refused;
  std::size_t counts[4] = {0, 0, 0, 0};
  for (std::uint32_t seed = first; seed < first + cases; ++seed) {
    auto stack = sdl::test::random_stack(seed);
    auto c = sdl::test::classify(stack.sdl, options);
    ++counts[static_cast<int>(c.outcome)];
    if (c.outcome == sdl::test::Outcome::InputError) ++refused[c.code];
    if (show && c.outcome != sdl::test::Outcome::Compiled)
      std::cout << stack.description << ": " << (c.code.empty() ? "internal error" : c.code) << '\n';
  }
  std::cout << fmt::format("{} generated stacks (seeds {}..{}), --infer={} --repair={}\n", cases, first,
                           first + cases - 1, infer, repair);
  std::cout << fmt::format("  compiled and checked   {}\n", counts[0]);
  std::cout << fmt::format("  refused (input error)  {}\n", counts[1]);
  for (const auto& [code, n] : refused) std::cout << fmt::format("    [{}] {}\n", code, n);
  std::cout << fmt::format("  mesh-invalid           {}\n", counts[2]);
  std::cout << fmt::format("  internal error         {}\n", counts[3]);
  return counts[3] ? 1 : 0;
}
