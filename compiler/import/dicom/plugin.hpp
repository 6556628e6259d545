// The DICOM module's interface. DCMTK, and what it loads in turn (ICU's
// data, libxml2, liblzma), took 4 ms of every sdlc start, twice for a large
// input (compiler/heap_setup.hpp starts sdlc again), while only an RTSTRUCT
// import needs them. So the reader lives in a module of its own, sdlc-dicom.so
// beside the binary, which compiler/import/dicom_loader.cpp opens on the
// first DICOM file.
#pragma once
#include <cstddef>
#include <cstdint>

#include "compiler/import/detail.hpp"

namespace sdl::import_detail {

// What both sides must agree on: the module comes from the same build, but a
// stale one left beside a newer binary is refused instead of trusted.
struct DicomPluginAbi {
  std::uint32_t version = 1;
  std::size_t options = sizeof(ImportOptions), diagnostics = sizeof(DiagnosticEngine),
              structure = sizeof(ImportedStructure);
  friend bool operator==(const DicomPluginAbi&, const DicomPluginAbi&) = default;
};

struct DicomPlugin {
  DicomPluginAbi abi;
  Result (*read_rtstruct)(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);
};

// The symbol the module defines and the loader looks up.
inline constexpr const char* kDicomPluginSymbol = "sdlc_dicom_plugin";
inline constexpr const char* kDicomPluginFile = "sdlc-dicom.so";

}  // namespace sdl::import_detail
