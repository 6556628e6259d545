// A small reader of the .vtp files sdlc writes (ASCII VTK XML PolyData), for
// tests: finds each DataArray by name and reads its numbers. Shares no code
// with the writer. Offsets must be 3, 6, 9, ...: sdlc writes triangles only.
#pragma once
#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl::test {

// The numbers between the opening tag whose Name is `name` and its closing
// tag, or nullopt when there is no such array or a word is not a number.
inline std::optional<std::vector<double>> vtp_array(std::string_view xml, std::string_view name) {
  const std::string key = "Name=\"" + std::string(name) + "\"";
  const std::size_t at = xml.find(key);
  if (at == std::string_view::npos) return std::nullopt;
  const std::size_t open = xml.rfind('<', at), start = xml.find('>', at);
  const std::size_t end = xml.find("</", start);
  if (open == std::string_view::npos || start == std::string_view::npos || end == std::string_view::npos)
    return std::nullopt;
  if (xml.substr(open, at - open).find("format=\"ascii\"") == std::string_view::npos &&
      xml.substr(at, start - at).find("format=\"ascii\"") == std::string_view::npos)
    return std::nullopt;
  std::vector<double> v;
  std::size_t p = start + 1;
  while (true) {
    while (p < end && std::string_view(" \t\r\n").find(xml[p]) != std::string_view::npos) ++p;
    if (p >= end) break;
    std::size_t q = p;
    while (q < end && std::string_view(" \t\r\n").find(xml[q]) == std::string_view::npos) ++q;
    double d = 0;
    auto [ptr, ec] = std::from_chars(xml.data() + p, xml.data() + q, d);
    if (ec != std::errc{} || ptr != xml.data() + q) return std::nullopt;
    v.push_back(d);
    p = q;
  }
  return v;
}

// Points, triangles, the `tube` cell data and the `tube_names` field data.
inline std::optional<Mesh> read_vtp(std::string_view xml, std::string& error) {
  auto points = vtp_array(xml, "Points"), conn = vtp_array(xml, "connectivity"),
       offsets = vtp_array(xml, "offsets"), tube = vtp_array(xml, "tube");
  if (!points || !conn || !offsets || !tube) {
    error = "missing or malformed Points, connectivity, offsets or tube";
    return std::nullopt;
  }
  if (points->size() % 3 || conn->size() != 3 * offsets->size() || tube->size() != offsets->size()) {
    error = "array sizes disagree";
    return std::nullopt;
  }
  Mesh m;
  for (std::size_t i = 0; i < points->size(); i += 3) m.add_vertex({(*points)[i], (*points)[i + 1], (*points)[i + 2]}, {});
  for (std::size_t t = 0; t < offsets->size(); ++t) {
    if ((*offsets)[t] != 3.0 * (t + 1)) {
      error = "a cell that is not a triangle";
      return std::nullopt;
    }
    Triangle tri;
    for (int k = 0; k < 3; ++k) {
      const double v = (*conn)[3 * t + k];
      if (v < 0 || v >= static_cast<double>(m.positions.size())) {
        error = "a vertex index out of range";
        return std::nullopt;
      }
      tri[k] = static_cast<std::uint32_t>(v);
    }
    TriangleOrigin o;
    o.tube = static_cast<std::uint32_t>((*tube)[t]);
    m.add_triangle(tri, o);
  }
  if (auto names = vtp_array(xml, "tube_names")) {
    std::string name;
    for (double c : *names) {
      if (c == 0) {
        m.tube_names.push_back(name);
        name.clear();
      } else {
        name += static_cast<char>(static_cast<unsigned char>(c));
      }
    }
  }
  return m;
}

}  // namespace sdl::test
