// STL writer and reader. Binary STL holds float32 corners; two vertices of
// a mesh that round to the same float32 weld into one when read back, which
// the shipped meshes never do (tests/runtime/mesh_formats_test.cpp).
#include "runtime/mesh/mesh_stl.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace sdl {
namespace {

Vec3 unit_normal(const Mesh& mesh, const Triangle& t) {
  const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
  const Vec3 n = cross(b - a, c - a);
  return norm(n) > 0 ? normalized(n) : Vec3{0, 0, 0};
}

template <class T>
void put(std::string& out, std::size_t& at, T value) {
  std::array<char, sizeof(T)> bytes;
  std::memcpy(bytes.data(), &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
  std::memcpy(out.data() + at, bytes.data(), bytes.size());
  at += sizeof(T);
}

template <class T>
T get(std::string_view bytes, std::size_t at) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), bytes.data() + at, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

std::string write_binary(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("too many triangles for STL");
  std::string out(84 + 50 * n, '\0');
  const std::string title =
      fmt::format("sdlc mesh: {} vertices, {} triangles", mesh.positions.size(), mesh.triangles.size());
  std::memcpy(out.data(), title.data(), std::min<std::size_t>(title.size(), 80));
  std::size_t at = 80;
  put(out, at, static_cast<std::uint32_t>(n));
  for (const Triangle& t : mesh.triangles) {
    const Vec3 nv = unit_normal(mesh, t);
    for (double c : {nv.x, nv.y, nv.z}) put(out, at, static_cast<float>(c));
    for (auto v : t)
      for (double c : {mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z})
        put(out, at, static_cast<float>(c));
    put(out, at, std::uint16_t{0});
  }
  return out;
}

std::string write_ascii(const Mesh& mesh) {
  std::string out = "solid sdlc\n";
  out.reserve(out.size() + mesh.triangles.size() * 260);
  auto it = std::back_inserter(out);
  for (const Triangle& t : mesh.triangles) {
    const Vec3 nv = unit_normal(mesh, t);
    fmt::format_to(it, FMT_COMPILE("facet normal {} {} {}\n outer loop\n"), nv.x, nv.y, nv.z);
    for (auto v : t) {
      const Vec3& p = mesh.positions[v];
      fmt::format_to(it, FMT_COMPILE("  vertex {} {} {}\n"), p.x, p.y, p.z);
    }
    out += " endloop\nendfacet\n";
  }
  out += "endsolid sdlc\n";
  return out;
}

// Corners to vertices, by exact coordinates.
class Welder {
 public:
  explicit Welder(Mesh& mesh) : mesh_(mesh) {}
  std::uint32_t vertex(Vec3 p) {
    auto key = [](double c) { return std::bit_cast<std::uint64_t>(c == 0 ? 0.0 : c); };
    const Key k{key(p.x), key(p.y), key(p.z)};
    auto [it, fresh] = ids_.try_emplace(k, static_cast<std::uint32_t>(mesh_.positions.size()));
    if (fresh) mesh_.add_vertex(p, {});
    return it->second;
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (auto v : k) h = (h ^ v) * 0x100000001b3ull + (h >> 29);
      return static_cast<std::size_t>(h);
    }
  };
  Mesh& mesh_;
  std::unordered_map<Key, std::uint32_t, Hash> ids_;
};

bool read_binary(std::string_view bytes, Mesh& mesh) {
  if (bytes.size() < 84) return false;
  const std::uint64_t n = get<std::uint32_t>(bytes, 80);
  if (bytes.size() != 84 + 50 * n) return false;
  Welder weld(mesh);
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t at = 84 + 50 * i + 12;
    Triangle t;
    for (int k = 0; k < 3; ++k)
      t[k] = weld.vertex({get<float>(bytes, at + 12 * k), get<float>(bytes, at + 12 * k + 4),
                          get<float>(bytes, at + 12 * k + 8)});
    mesh.add_triangle(t, {});
  }
  return true;
}

struct StlError {
  std::string message;
};

// ASCII STL as words, with the line each is on.
class Words {
 public:
  explicit Words(std::string_view text) : text_(text) {}
  bool next(std::string_view& w) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) {
      line_ = last_line_;  // errors at the end name the last line that says something
      return false;
    }
    last_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    w = text_.substr(start, pos_ - start);
    return true;
  }
  // The rest of the current line (a solid's name).
  std::string_view rest_of_line() {
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    std::string_view r = text_.substr(pos_, end - pos_);
    pos_ = end;
    while (!r.empty() && is_space(r.front())) r.remove_prefix(1);
    while (!r.empty() && is_space(r.back())) r.remove_suffix(1);
    return r;
  }
  std::size_t line() const { return line_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 1, last_line_ = 1;
};

void read_ascii(std::string_view text, Mesh& mesh) {
  Words words(text);
  auto fail = [&](const std::string& m) { return StlError{fmt::format("line {}: {}", words.line(), m)}; };
  std::string_view w;
  auto expect = [&](std::string_view want) {
    if (!words.next(w)) throw fail(fmt::format("the file ends where '{}' should be", want));
    if (w != want) throw fail(fmt::format("expected '{}', found '{}'", want, w));
  };
  auto number = [&]() {
    if (!words.next(w)) throw fail("the file ends where a number should be");
    double v = 0;
    const char* b = w.data() + (!w.empty() && w.front() == '+');
    auto [p, ec] = std::from_chars(b, w.data() + w.size(), v);
    if (ec != std::errc{} || p != w.data() + w.size()) throw fail(fmt::format("'{}' is not a number", w));
    return v;
  };
  Welder weld(mesh);
  if (!words.next(w) || w != "solid") throw StlError{"line 1: not an STL file (neither binary nor 'solid ...')"};
  while (true) {
    TriangleOrigin o;
    o.tube = static_cast<std::uint32_t>(mesh.tube_names.size());
    std::string name(words.rest_of_line());
    mesh.tube_names.push_back(name.empty() ? "solid" + std::to_string(o.tube) : name);
    while (true) {
      if (!words.next(w)) throw fail("the file ends inside a solid (no 'endsolid')");
      if (w == "endsolid") break;
      if (w != "facet") throw fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", w));
      expect("normal");
      for (int k = 0; k < 3; ++k) number();
      expect("outer");
      expect("loop");
      Triangle t;
      for (auto& v : t) {
        expect("vertex");
        const double x = number(), y = number(), z = number();
        v = weld.vertex({x, y, z});
      }
      expect("endloop");
      expect("endfacet");
      mesh.add_triangle(t, o);
    }
    words.rest_of_line();
    if (!words.next(w)) break;
    if (w != "solid") throw fail(fmt::format("expected 'solid' or the end of the file, found '{}'", w));
  }
}

}  // namespace

std::string write_stl(const Mesh& mesh, const StlOptions& options) {
  return options.encoding == StlEncoding::Binary ? write_binary(mesh) : write_ascii(mesh);
}

std::optional<Mesh> read_stl(std::string_view bytes, std::string& error) {
  try {
    Mesh mesh;
    if (read_binary(bytes, mesh)) return mesh;
    mesh = Mesh{};
    read_ascii(bytes, mesh);
    return mesh;
  } catch (const StlError& e) {
    error = e.message;
  } catch (const std::bad_alloc&) {
    error = "out of memory while reading the STL file";
  }
  return std::nullopt;
}

}  // namespace sdl
