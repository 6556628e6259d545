// What the two JSON importers (plain JSON, PyReconstruct) share.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "compiler/import/detail.hpp"

namespace sdl::import_detail {

using json = nlohmann::json;

// nlohmann's messages start with "[json.exception.parse_error.101] "; the
// code means nothing to a user.
inline std::string plain(const char* what) {
  std::string s = what;
  std::size_t k = s.find("] ");
  return k == std::string::npos ? s : s.substr(k + 2);
}

// The file parsed as JSON; a malformed one is reported (at its byte) through rep.
inline std::optional<json> read_json(const std::string& path, Reporter& rep, DiagnosticEngine& diags) {
  auto text = read_file(path, diags);
  if (!text) return std::nullopt;
  try {
    return json::parse(*text);
  } catch (const json::parse_error& e) {
    rep.error("byte {}: malformed JSON: {}", e.byte, plain(e.what()));
    return std::nullopt;
  }
}

inline std::optional<double> finite_number(const json& j) {
  if (!j.is_number()) return std::nullopt;
  double v = j.get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace sdl::import_detail
