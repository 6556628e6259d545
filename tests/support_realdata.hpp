// The one gate for tests that read ../shared/realdata (files drawn by other
// people's tools, kept beside the repository, not in it). A clone with
// nothing beside it skips those tests and says why; CI (CI=true) fails
// instead, so the real-data tests cannot silently stop running there.
// Every such test case is tagged [realdata]: ctest runs them as the separate
// entries <suite>-realdata, reported as skipped when the data is absent.
#pragma once
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace sdl::test {

inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) != "" && std::string(ci) != "false" && std::string(ci) != "0";
}

// The path of ../shared/realdata/REL, or nullopt (the caller returns) when it
// is absent: then a warning naming the file, or under CI a failure.
//   const auto path = test::realdata("class_series.jser");
//   if (!path) return;
inline std::optional<std::string> realdata(const std::string& rel) {
  const std::string path = std::string(SDLC_SHARED_DIR) + "/realdata/" + rel;
  if (std::filesystem::exists(path)) return path;
  if (under_ci()) FAIL("CI=true but the real data " << path << " is absent: CI must run every [realdata] test");
  WARN("skipped: needs " << path << ", which is absent (a clone with nothing beside it)");
  SUCCEED("realdata absent, skipped");
  return std::nullopt;
}

}  // namespace sdl::test
