#include "passes/registry.hpp"

#include <array>

namespace sdl {
namespace {
constexpr std::array kPasses = {
#define PASS(fn, name, summary) PassInfo{name, summary, &fn},
#include "passes/registry.def"
#undef PASS
};
}  // namespace

std::span<const PassInfo> all_passes() { return kPasses; }

const PassInfo* find_pass(std::string_view name) {
  for (const auto& p : kPasses)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace sdl
