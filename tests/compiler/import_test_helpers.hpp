// Small fixtures for the importer tests: a scratch folder, a file writer and
// lookups into an imported structure.
#pragma once
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "compiler/import/import.hpp"

namespace sdl::import_test {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> n{0};
    path = std::filesystem::temp_directory_path() /
           ("sdlc_import_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& leaf, const std::string& text) const {
    auto p = path / leaf;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string operator/(const std::string& leaf) const { return (path / leaf).string(); }
};

inline const ImportedStructure* find(const std::vector<ImportedStructure>& v, const std::string& name) {
  for (const auto& s : v)
    if (s.name == name) return &s;
  return nullptr;
}

inline bool has_message(const DiagnosticEngine& d, DiagKind kind, const std::string& part) {
  for (const auto& x : d.diagnostics())
    if (x.kind == kind && x.message.find(part) != std::string::npos) return true;
  return false;
}

inline std::string messages(const DiagnosticEngine& d) {
  std::string s;
  for (const auto& x : d.diagnostics()) s += x.message + "\n";
  return s;
}

}  // namespace sdl::import_test
