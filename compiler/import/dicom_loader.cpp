// Opens the DICOM module (compiler/import/dicom/plugin.hpp) on the first
// RTSTRUCT and passes each one to it. It is looked for beside the object that
// holds this code (sdlc, a test binary, the Python module) and in that
// folder's parent (build/tests/ and build/python/ sit under build/), then
// beside /proc/self/exe.
#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <vector>

#include "compiler/import/dicom/plugin.hpp"

namespace sdl::import_detail {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  const DicomPlugin* plugin = nullptr;
  std::string why;  // when not loaded: where it was looked for and what failed
};

std::vector<fs::path> module_candidates() {
  std::vector<fs::path> dirs;
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&module_candidates), &info) && info.dli_fname &&
      fs::path(info.dli_fname).is_absolute())
    dirs.push_back(fs::path(info.dli_fname).parent_path());
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path());
  std::vector<fs::path> out;
  for (const auto& d : dirs)
    for (const auto& c : {d / kDicomPluginFile, d.parent_path() / kDicomPluginFile})
      if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  return out;
}

Loaded load() {
  Loaded r;
  std::string tried;
  for (const auto& path : module_candidates()) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path.string();
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = dlerror();
      r.why = fmt::format("cannot load {}: {}", path.string(), e ? e : "unknown error");
      return r;
    }
    const auto* plugin = static_cast<const DicomPlugin*>(dlsym(handle, kDicomPluginSymbol));
    if (!plugin || !(plugin->abi == DicomPluginAbi{})) {
      r.why = fmt::format("{} is from another build of sdlc (rebuild it with sdlc)", path.string());
      return r;
    }
    r.plugin = plugin;
    return r;
  }
  r.why = fmt::format("{} is not beside sdlc (looked for {}); it is built with sdlc", kDicomPluginFile, tried);
  return r;
}

}  // namespace

Result import_rtstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  static const Loaded loaded = load();  // once; kept open for the process
  if (!loaded.plugin) {
    Reporter(diags, path).error("reading DICOM needs sdlc's DICOM module: {}", loaded.why);
    return std::nullopt;
  }
  return loaded.plugin->read_rtstruct(path, options, diags);
}

}  // namespace sdl::import_detail
