#include "compiler/import_detail.hpp"
namespace sdl::import_detail {
Result import_pyreconstruct(const std::string&, const ImportOptions&, DiagnosticEngine&) { return std::nullopt; }
Result import_json(const std::string&, const ImportOptions&, DiagnosticEngine&) { return std::nullopt; }
Result import_csv(const std::string&, const ImportOptions&, DiagnosticEngine&) { return std::nullopt; }
}
