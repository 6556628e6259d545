// Pass registry: every pass by name, from passes/registry.def.
#pragma once
#include <span>
#include <string_view>

#include "passes/pass.hpp"

namespace sdl {

struct PassInfo {
  std::string_view name;
  std::string_view summary;
  PassFn run;
};

std::span<const PassInfo> all_passes();
const PassInfo* find_pass(std::string_view name);

}  // namespace sdl
