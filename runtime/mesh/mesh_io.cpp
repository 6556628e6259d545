// OBJ and PLY writers and readers. The writers print doubles in the shortest
// form that reads back to the same value; the readers trust no count in the
// file: every element is bounded by the bytes that remain before anything is
// allocated for it, and every read is bounds-checked.
#include "runtime/mesh/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <iterator>
#include <limits>
#include <map>
#include <type_traits>
#include <vector>

namespace sdl {
namespace {

std::uint32_t tube_of(const Mesh& mesh, std::size_t t) {
  return t < mesh.triangle_origins.size() ? mesh.triangle_origins[t].tube : 0;
}

// Names stay on one line; OBJ group names also lose their spaces.
std::string clean_name(std::string_view name, bool no_spaces, std::size_t index) {
  std::string s;
  for (char c : name) {
    auto u = static_cast<unsigned char>(c);
    bool space = u <= ' ' || u == 0x7f;
    s += space && (no_spaces || u != ' ') ? (no_spaces ? '_' : ' ') : c;
  }
  if (s.empty()) s = fmt::format("tube{}", index);
  return s;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size());
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= n.size() || t[1] >= n.size() || t[2] >= n.size()) continue;
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    Vec3 w = cross(b - a, c - a);  // twice the area, along the normal
    for (auto v : t) n[v] += w;
  }
  for (auto& v : n) v = norm(v) > 0 ? normalized(v) : Vec3{0, 0, 1};
  return n;
}

// The normals to write: the mesh's own when it has them.
std::vector<Vec3> normals_to_write(const Mesh& mesh) {
  return mesh.normals.size() == mesh.positions.size() ? mesh.normals : vertex_normals(mesh);
}

// Text written line by line through a raw pointer, with compiled format
// strings: each line's worst case is made room for first, so there is no
// format parsing and no capacity check per character.
class Lines {
 public:
  explicit Lines(std::string start, std::size_t guess) : s_(std::move(start)), n_(s_.size()) {
    s_.resize(n_ + guess);
  }
  template <class Compiled, class... T>
  void add(std::size_t max_size, const Compiled& format, const T&... args) {
    if (n_ + max_size > s_.size()) s_.resize(std::max(2 * s_.size(), n_ + max_size));
    n_ = static_cast<std::size_t>(fmt::format_to(s_.data() + n_, format, args...) - s_.data());
  }
  std::string take() {
    s_.resize(n_);
    return std::move(s_);
  }

 private:
  std::string s_;
  std::size_t n_;
};

// Longest texts of one number: "-1.2345678901234567e-308", an unsigned 64-bit integer.
constexpr std::size_t kReal = 25, kInt = 21;

// Writes value little-endian at out and returns the position after it.
template <class T>
char* put(char* out, T value) {
  std::array<char, sizeof(T)> bytes;
  std::memcpy(bytes.data(), &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
  std::memcpy(out, bytes.data(), bytes.size());
  return out + sizeof(T);
}

}  // namespace

std::string write_obj(const Mesh& mesh, const ObjOptions& options) {
  Lines out(fmt::format("# sdlc mesh: {} vertices, {} triangles\n", mesh.positions.size(), mesh.triangles.size()),
            mesh.positions.size() * 40 + mesh.triangles.size() * (options.normals ? 40 : 24));
  for (const Vec3& p : mesh.positions) out.add(3 + 3 * kReal, FMT_COMPILE("v {} {} {}\n"), p.x, p.y, p.z);
  if (options.normals)
    for (const Vec3& n : normals_to_write(mesh)) out.add(4 + 3 * kReal, FMT_COMPILE("vn {} {} {}\n"), n.x, n.y, n.z);
  auto face = [&](const Triangle& t) {
    if (options.normals)
      out.add(6 + 6 * kInt + 6, FMT_COMPILE("f {0}//{0} {1}//{1} {2}//{2}\n"), t[0] + 1ull, t[1] + 1ull,
              t[2] + 1ull);
    else
      out.add(6 + 3 * kInt, FMT_COMPILE("f {} {} {}\n"), t[0] + 1ull, t[1] + 1ull, t[2] + 1ull);
  };
  if (mesh.tube_names.empty()) {
    for (const Triangle& t : mesh.triangles) face(t);
  } else {
    // Group by tube, keeping the mesh's order within each; unknown tubes go last.
    const std::size_t ntubes = mesh.tube_names.size();
    std::vector<std::vector<std::uint32_t>> groups(ntubes + 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      groups[std::min<std::size_t>(tube_of(mesh, t), ntubes)].push_back(static_cast<std::uint32_t>(t));
    for (std::size_t g = 0; g <= ntubes; ++g) {
      if (g == ntubes && groups[g].empty()) break;
      std::string name = g < ntubes ? clean_name(mesh.tube_names[g], true, g) : std::string("no_tube");
      out.add(3 + name.size(), FMT_COMPILE("g {}\n"), name);
      for (auto t : groups[g]) face(mesh.triangles[t]);
    }
  }
  return out.take();
}

namespace {

// `vertices`: how many the file holds (fewer than the mesh's when compacting).
std::string ply_header(const Mesh& mesh, const PlyOptions& options, std::size_t vertices) {
  const bool dbl = options.double_precision;
  std::string s;
  s += "ply\n";
  s += options.encoding == PlyEncoding::Ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  s += fmt::format("comment sdlc mesh: {} vertices, {} triangles\n", vertices, mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.tube_names.size(); ++i)
    s += fmt::format("comment tube {}\n", clean_name(mesh.tube_names[i], false, i));
  s += fmt::format("element vertex {}\n", vertices);
  for (const char* axis : {"x", "y", "z"}) s += fmt::format("property {} {}\n", dbl ? "double" : "float", axis);
  if (options.normals)
    for (const char* axis : {"nx", "ny", "nz"}) s += fmt::format("property {} {}\n", dbl ? "double" : "float", axis);
  s += fmt::format("element face {}\n", mesh.triangles.size());
  s += "property list uchar uint vertex_indices\n";
  if (options.tube_ids) s += "property int tube\n";
  s += "end_header\n";
  return s;
}

std::string ascii_ply(std::string header, const Mesh& mesh, const PlyOptions& options) {
  const bool dbl = options.double_precision;
  Lines out(std::move(header), mesh.positions.size() * (options.normals ? 72 : 36) + mesh.triangles.size() * 24);
  const std::vector<Vec3> normals = options.normals ? normals_to_write(mesh) : std::vector<Vec3>{};
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    if (dbl)
      out.add(3 + 3 * kReal, FMT_COMPILE("{} {} {}"), p.x, p.y, p.z);
    else
      out.add(3 + 3 * kReal, FMT_COMPILE("{} {} {}"), static_cast<float>(p.x), static_cast<float>(p.y),
              static_cast<float>(p.z));
    if (options.normals && dbl)
      out.add(3 + 3 * kReal, FMT_COMPILE(" {} {} {}"), normals[v].x, normals[v].y, normals[v].z);
    else if (options.normals)
      out.add(3 + 3 * kReal, FMT_COMPILE(" {} {} {}"), static_cast<float>(normals[v].x),
              static_cast<float>(normals[v].y), static_cast<float>(normals[v].z));
    out.add(1, FMT_COMPILE("\n"));
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tr = mesh.triangles[t];
    if (options.tube_ids)
      out.add(6 + 4 * kInt, FMT_COMPILE("3 {} {} {} {}\n"), tr[0], tr[1], tr[2],
              static_cast<std::int32_t>(tube_of(mesh, t)));
    else
      out.add(6 + 3 * kInt, FMT_COMPILE("3 {} {} {}\n"), tr[0], tr[1], tr[2]);
  }
  return out.take();
}

constexpr std::uint32_t kNoVertex = 0xFFFFFFFFu;

// Binary records, filled through a pointer: appending value by value costs
// a capacity check and a size update per byte group.
struct BinaryBody {
  const Mesh& mesh;
  bool dbl, tube_ids;
  const std::vector<Vec3>* normals = nullptr;  // written after each position when set
  // When set: the file's vertex of each mesh vertex, kNoVertex for one left out.
  const std::vector<std::uint32_t>* renumber = nullptr;
  std::size_t vertex_count = mesh.positions.size();  // in the file

  std::size_t vertex_bytes() const { return (normals ? 6 : 3) * (dbl ? 8 : 4); }
  std::size_t face_bytes() const { return 1 + 12 + (tube_ids ? 4 : 0); }
  std::size_t size() const { return vertex_count * vertex_bytes() + mesh.triangles.size() * face_bytes(); }

  // Mesh vertices [from, to); with renumber, only the kept ones.
  char* vertices(char* out, std::size_t from, std::size_t to) const {
    for (std::size_t v = from; v < to; ++v) {
      if (renumber && (*renumber)[v] == kNoVertex) continue;
      out = vec(out, mesh.positions[v]);
      if (normals) out = vec(out, (*normals)[v]);
    }
    return out;
  }
  char* vec(char* out, const Vec3& p) const {
    if (dbl) {
      out = put<double>(out, p.x);
      out = put<double>(out, p.y);
      return put<double>(out, p.z);
    }
    out = put<float>(out, static_cast<float>(p.x));
    out = put<float>(out, static_cast<float>(p.y));
    return put<float>(out, static_cast<float>(p.z));
  }
  char* faces(char* out, std::size_t from, std::size_t to) const {
    for (std::size_t t = from; t < to; ++t) {
      out = put<std::uint8_t>(out, 3);
      for (auto v : mesh.triangles[t])
        out = put<std::uint32_t>(out, renumber && v < renumber->size() ? (*renumber)[v] : v);
      if (tube_ids) out = put<std::int32_t>(out, static_cast<std::int32_t>(tube_of(mesh, t)));
    }
    return out;
  }
};

void write_binary_ply(const BinaryBody& body, const PlyOptions& options, ByteSink& sink) {
  const Mesh& mesh = body.mesh;
  const std::string header = ply_header(mesh, options, body.vertex_count);
  sink.expect(header.size() + body.size());
  sink.append(header);
  // One buffer that stays in cache, refilled per piece.
  constexpr std::size_t kPiece = 256 << 10;
  std::vector<char> buffer(kPiece);
  auto pieces = [&](std::size_t count, std::size_t record, auto fill) {
    const std::size_t per = kPiece / record;
    for (std::size_t i = 0; i < count; i += per) {
      const char* end = (body.*fill)(buffer.data(), i, std::min(count, i + per));
      sink.append({buffer.data(), static_cast<std::size_t>(end - buffer.data())});
    }
  };
  pieces(mesh.positions.size(), body.vertex_bytes(), &BinaryBody::vertices);
  pieces(mesh.triangles.size(), body.face_bytes(), &BinaryBody::faces);
}

}  // namespace

std::string write_ply(const Mesh& mesh, const PlyOptions& options) {
  std::string s = ply_header(mesh, options, mesh.positions.size());
  if (options.encoding == PlyEncoding::Ascii) return ascii_ply(std::move(s), mesh, options);
  const std::vector<Vec3> normals = options.normals ? normals_to_write(mesh) : std::vector<Vec3>{};
  const BinaryBody body{mesh, options.double_precision, options.tube_ids, options.normals ? &normals : nullptr};
  const std::size_t header = s.size();
  s.resize(header + body.size());
  char* out = body.vertices(s.data() + header, 0, mesh.positions.size());
  body.faces(out, 0, mesh.triangles.size());
  return s;
}

void write_ply(const Mesh& mesh, const PlyOptions& options, ByteSink& sink) {
  if (options.encoding == PlyEncoding::Ascii) {
    const std::string s = write_ply(mesh, options);
    sink.expect(s.size());
    sink.append(s);
    return;
  }
  const std::vector<Vec3> normals = options.normals ? normals_to_write(mesh) : std::vector<Vec3>{};
  write_binary_ply(BinaryBody{mesh, options.double_precision, options.tube_ids, options.normals ? &normals : nullptr},
                   options, sink);
}

void write_compacted_ply(const Mesh& mesh, const PlyOptions& options, ByteSink& sink) {
  Mesh storage;
  if (options.encoding == PlyEncoding::Ascii || options.normals) return write_ply(compacted(mesh, storage), options, sink);
  // compact_mesh's numbering: the used vertices in order.
  std::vector<std::uint32_t> renumber(mesh.positions.size(), kNoVertex);
  for (const auto& t : mesh.triangles)
    for (auto v : t)
      if (v < renumber.size()) renumber[v] = 0;
  std::uint32_t kept = 0;
  for (auto& r : renumber)
    if (r != kNoVertex) r = kept++;
  if (kept == renumber.size()) return write_ply(mesh, options, sink);
  BinaryBody body{mesh, options.double_precision, options.tube_ids};
  body.renumber = &renumber;
  body.vertex_count = kept;
  write_binary_ply(body, options, sink);
}

// ---------------------------------------------------------------- PLY reader

namespace {

enum class PlyType : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

std::optional<PlyType> ply_type(std::string_view s) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::I8},    {"int8", PlyType::I8},     {"uchar", PlyType::U8},   {"uint8", PlyType::U8},
      {"short", PlyType::I16},  {"int16", PlyType::I16},   {"ushort", PlyType::U16}, {"uint16", PlyType::U16},
      {"int", PlyType::I32},    {"int32", PlyType::I32},   {"uint", PlyType::U32},   {"uint32", PlyType::U32},
      {"float", PlyType::F32},  {"float32", PlyType::F32}, {"double", PlyType::F64}, {"float64", PlyType::F64}};
  for (auto& [name, type] : names)
    if (name == s) return type;
  return std::nullopt;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 8;
}

bool is_integer(PlyType t) { return t != PlyType::F32 && t != PlyType::F64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::F64;  // of the items, for a list
  bool list = false;
  PlyType count_type = PlyType::U8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  std::size_t line = 0;
};

enum class PlyFormat : std::uint8_t { Ascii, Little, Big };

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

template <class T>
bool parse_number(std::string_view s, T& value) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty() || (s[0] == '-' && std::is_unsigned_v<T>)) return false;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size();
}

// A thrown message; caught at the reader's entry point and returned as text.
struct ReadError {
  std::string message;
};

// What a read is for, formatted only when it fails: "property x of vertex 7".
struct ReadWhat {
  bool list;
  const std::string& property;
  const std::string& element;
  std::uint64_t index;
};

std::string describe(const ReadWhat& w) {
  return fmt::format("{} {} of {} {}", w.list ? "the list" : "property", w.property, w.element, w.index);
}

// Reads one value at a time, in either encoding, with the location of each read.
class PlyBody {
 public:
  PlyBody(std::string_view bytes, std::size_t offset, std::size_t line, PlyFormat format)
      : bytes_(bytes), pos_(offset), line_(line), format_(format) {}

  std::string where() const {
    return format_ == PlyFormat::Ascii ? fmt::format("line {}", line_) : fmt::format("byte {}", pos_);
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool ascii() const { return format_ == PlyFormat::Ascii; }

  // Integer-typed value (list counts, indices); fails on a float type in text.
  std::int64_t integer(PlyType type, const ReadWhat& what) {
    if (ascii()) {
      std::string_view tok = token(what);
      std::int64_t v = 0;
      if (!parse_number(tok, v) || !in_range(type, static_cast<double>(v)))
        fail(fmt::format("'{}' is not a valid {} for {}", tok, type_label(type), describe(what)));
      return v;
    }
    return static_cast<std::int64_t>(binary(type, what));
  }

  double number(PlyType type, const ReadWhat& what) {
    if (!ascii()) return binary(type, what);
    std::string_view tok = token(what);
    if (is_integer(type)) {
      std::int64_t v = 0;
      if (!parse_number(tok, v) || !in_range(type, static_cast<double>(v)))
        fail(fmt::format("'{}' is not a valid {} for {}", tok, type_label(type), describe(what)));
      return static_cast<double>(v);
    }
    if (type == PlyType::F32) {
      float f = 0;
      if (!parse_number(tok, f)) fail(fmt::format("'{}' is not a number for {}", tok, describe(what)));
      return f;
    }
    double d = 0;
    if (!parse_number(tok, d)) fail(fmt::format("'{}' is not a number for {}", tok, describe(what)));
    return d;
  }

  void finish() {
    if (ascii()) {
      skip_space();
      if (pos_ < bytes_.size()) fail("unexpected data after the last element");
    } else if (pos_ < bytes_.size()) {
      fail(fmt::format("{} unexpected bytes after the last element", bytes_.size() - pos_));
    }
  }

  [[noreturn]] void fail(const std::string& message) const { throw ReadError{where() + ": " + message}; }

 private:
  static const char* type_label(PlyType t) {
    switch (t) {
      case PlyType::I8: return "char";
      case PlyType::U8: return "uchar";
      case PlyType::I16: return "short";
      case PlyType::U16: return "ushort";
      case PlyType::I32: return "int";
      case PlyType::U32: return "uint";
      case PlyType::F32: return "float";
      case PlyType::F64: return "double";
    }
    return "value";
  }

  static bool in_range(PlyType t, double v) {
    switch (t) {
      case PlyType::I8: return v >= -128 && v <= 127;
      case PlyType::U8: return v >= 0 && v <= 255;
      case PlyType::I16: return v >= -32768 && v <= 32767;
      case PlyType::U16: return v >= 0 && v <= 65535;
      case PlyType::I32: return v >= -2147483648.0 && v <= 2147483647.0;
      case PlyType::U32: return v >= 0 && v <= 4294967295.0;
      default: return true;
    }
  }

  void skip_space() {
    while (pos_ < bytes_.size()) {
      char c = bytes_[pos_];
      if (c == '\n') ++line_;
      else if (c != ' ' && c != '\t' && c != '\r') break;
      ++pos_;
    }
  }

  std::string_view token(const ReadWhat& what) {
    skip_space();
    if (pos_ >= bytes_.size()) fail(fmt::format("file ends before {}", describe(what)));
    std::size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    return bytes_.substr(start, pos_ - start);
  }

  double binary(PlyType type, const ReadWhat& what) {
    std::size_t n = type_size(type);
    if (remaining() < n) fail(fmt::format("file ends inside {}", describe(what)));
    std::array<unsigned char, 8> b{};
    std::memcpy(b.data(), bytes_.data() + pos_, n);
    bool swap = (format_ == PlyFormat::Big) != (std::endian::native == std::endian::big);
    if (swap) std::reverse(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    pos_ += n;
    auto get = [&](auto v) {
      std::memcpy(&v, b.data(), sizeof v);
      return static_cast<double>(v);
    };
    switch (type) {
      case PlyType::I8: return get(std::int8_t{});
      case PlyType::U8: return get(std::uint8_t{});
      case PlyType::I16: return get(std::int16_t{});
      case PlyType::U16: return get(std::uint16_t{});
      case PlyType::I32: return get(std::int32_t{});
      case PlyType::U32: return get(std::uint32_t{});
      case PlyType::F32: return get(float{});
      case PlyType::F64: return get(double{});
    }
    return 0;
  }

  std::string_view bytes_;
  std::size_t pos_;
  std::size_t line_;
  PlyFormat format_;
};

// A PLY header: the encoding, the elements with their properties, the tube
// names of `comment tube` lines, and where the body starts.
struct PlyHeader {
  PlyFormat format{};
  std::vector<PlyElement> elements;
  std::vector<std::string> tube_names;
  std::size_t body_offset = 0, body_line = 0;
};

// The header: text lines up to end_header.
PlyHeader read_ply_header(std::string_view bytes) {
  std::size_t pos = 0, line = 0;
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= bytes.size()) return std::nullopt;
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view l = bytes.substr(pos, end - pos);
    pos = std::min(end + 1, bytes.size());
    ++line;
    return l;
  };
  auto header_error = [&](const std::string& m) { return ReadError{fmt::format("line {}: {}", line, m)}; };

  auto first = next_line();
  if (!first || split(*first) != std::vector<std::string_view>{"ply"})
    throw ReadError{"line 1: not a PLY file (the first line is not 'ply')"};
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  std::vector<std::string> tube_names;
  bool ended = false;
  while (auto l = next_line()) {
    auto w = split(*l);
    if (w.empty()) continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "comment") {
      if (w.size() >= 3 && w[1] == "tube") {
        std::string_view rest = *l;
        rest.remove_prefix(static_cast<std::size_t>(w[2].data() - l->data()));
        while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.remove_suffix(1);
        tube_names.emplace_back(rest);
      }
      continue;
    }
    if (w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3) throw header_error("expected 'format <encoding> 1.0'");
      if (w[1] == "ascii") format = PlyFormat::Ascii;
      else if (w[1] == "binary_little_endian") format = PlyFormat::Little;
      else if (w[1] == "binary_big_endian") format = PlyFormat::Big;
      else throw header_error(fmt::format("unknown format '{}'", w[1]));
      if (w[2] != "1.0") throw header_error(fmt::format("unsupported PLY version '{}'", w[2]));
      continue;
    }
    if (w[0] == "element") {
      PlyElement e;
      if (w.size() != 3 || !parse_number(w[2], e.count))
        throw header_error("expected 'element <name> <count>'");
      e.name = std::string(w[1]);
      e.line = line;
      elements.push_back(std::move(e));
      continue;
    }
    if (w[0] == "property") {
      if (elements.empty()) throw header_error("property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        auto ct = ply_type(w[2]), it = ply_type(w[3]);
        if (!ct || !it) throw header_error(fmt::format("unknown property type '{}'", !ct ? w[2] : w[3]));
        if (!is_integer(*ct)) throw header_error("a list count must have an integer type");
        p.list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        auto t = ply_type(w[1]);
        if (!t) throw header_error(fmt::format("unknown property type '{}'", w[1]));
        p.type = *t;
        p.name = std::string(w[2]);
      } else {
        throw header_error("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      elements.back().props.push_back(std::move(p));
      continue;
    }
    throw header_error(fmt::format("unknown header keyword '{}'", w[0]));
  }
  if (!ended) throw ReadError{fmt::format("line {}: the header has no end_header line", line)};
  if (!format) throw ReadError{"the header has no format line"};
  return {*format, std::move(elements), std::move(tube_names), pos, line + 1};
}

// Where a mesh is in the elements: vertex x, y and z; face vertex indices and tube.
struct PlyLayout {
  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  int px = -1, py = -1, pz = -1, pidx = -1, ptube = -1;
};

// Which properties matter, and that they have usable types.
PlyLayout find_mesh_properties(const std::vector<PlyElement>& elements) {
  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex" && !vertex_el) vertex_el = &e;
    if (e.name == "face" && !face_el) face_el = &e;
  }
  auto find_prop = [](const PlyElement* e, std::string_view name) -> int {
    if (!e) return -1;
    for (std::size_t i = 0; i < e->props.size(); ++i)
      if (e->props[i].name == name) return static_cast<int>(i);
    return -1;
  };
  int px = find_prop(vertex_el, "x"), py = find_prop(vertex_el, "y"), pz = find_prop(vertex_el, "z");
  if (vertex_el && (px < 0 || py < 0 || pz < 0 || vertex_el->props[px].list || vertex_el->props[py].list ||
                    vertex_el->props[pz].list))
    throw ReadError{fmt::format("line {}: element vertex needs scalar x, y and z properties", vertex_el->line)};
  if (vertex_el && vertex_el->count > std::numeric_limits<std::uint32_t>::max())
    throw ReadError{fmt::format("line {}: {} vertices is more than this reader supports", vertex_el->line,
                                vertex_el->count)};
  int pidx = find_prop(face_el, "vertex_indices");
  if (pidx < 0) pidx = find_prop(face_el, "vertex_index");
  int ptube = find_prop(face_el, "tube");
  if (face_el) {
    if (pidx < 0 || !face_el->props[pidx].list)
      throw ReadError{fmt::format("line {}: element face needs a list property vertex_indices", face_el->line)};
    if (!is_integer(face_el->props[pidx].type))
      throw ReadError{fmt::format("line {}: face vertex indices must have an integer type", face_el->line)};
    if (ptube >= 0 && (face_el->props[ptube].list || !is_integer(face_el->props[ptube].type))) ptube = -1;
  }
  return {vertex_el, face_el, px, py, pz, pidx, ptube};
}

// The body, element by element: vertices, faces as fans of triangles, other
// elements read and dropped; every index checked against the vertices.
Mesh read_ply_body(std::string_view bytes, PlyHeader& h) {
  const auto [vertex_el, face_el, px, py, pz, pidx, ptube] = find_mesh_properties(h.elements);
  Mesh mesh;
  mesh.tube_names = std::move(h.tube_names);
  PlyBody body(bytes, h.body_offset, h.body_line, h.format);
  bool vertices_read = false;
  std::vector<std::int64_t> items;
  for (const auto& e : h.elements) {
    if (e.props.empty() || e.count == 0) continue;
    // Each element takes at least this many bytes, so a bogus count fails here.
    std::size_t min_size = 0;
    for (const auto& p : e.props)
      min_size += body.ascii() ? 2 : (p.list ? type_size(p.count_type) : type_size(p.type));
    std::uint64_t room = (body.remaining() + (body.ascii() ? 1 : 0)) / min_size;
    if (e.count > room)
      body.fail(fmt::format("element {} declares {} elements but only {} bytes remain", e.name, e.count,
                            body.remaining()));
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
    if (is_vertex) {
      mesh.positions.reserve(e.count);
      mesh.origins.reserve(e.count);
      mesh.added.reserve(e.count);
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      std::uint32_t tube = 0;
      items.clear();
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        if (!p.list) {
          const ReadWhat what{false, p.name, e.name, i};
          int ik = static_cast<int>(k);
          if (is_face && ik == ptube) {
            std::int64_t v = body.integer(p.type, what);
            tube = v < 0 || v > std::numeric_limits<std::uint32_t>::max() ? 0 : static_cast<std::uint32_t>(v);
            continue;
          }
          double v = body.number(p.type, what);
          if (is_vertex) {
            if (ik == px) xyz[0] = v;
            if (ik == py) xyz[1] = v;
            if (ik == pz) xyz[2] = v;
          }
          continue;
        }
        const ReadWhat what{true, p.name, e.name, i};
        std::int64_t n = body.integer(p.count_type, what);
        if (n < 0) body.fail(fmt::format("negative list length {} in {}", n, describe(what)));
        std::size_t item_min = body.ascii() ? 2 : type_size(p.type);
        if (static_cast<std::uint64_t>(n) > (body.remaining() + 1) / item_min)
          body.fail(
              fmt::format("{} declares {} items but only {} bytes remain", describe(what), n, body.remaining()));
        bool indices = is_face && static_cast<int>(k) == pidx;
        for (std::int64_t j = 0; j < n; ++j) {
          if (indices) items.push_back(body.integer(p.type, what));
          else body.number(p.type, what);
        }
        if (indices) {
          if (n < 3) body.fail(fmt::format("face {} has {} vertices; a face needs at least 3", i, n));
          for (auto v : items)
            if (v < 0 || (vertices_read && static_cast<std::uint64_t>(v) >= mesh.positions.size()))
              body.fail(fmt::format("face {} refers to vertex {} but there are {} vertices", i, v,
                                    mesh.positions.size()));
        }
      }
      if (is_vertex) mesh.add_vertex({xyz[0], xyz[1], xyz[2]}, {});
      if (is_face) {
        for (std::size_t j = 1; j + 1 < items.size(); ++j) {
          Triangle t{static_cast<std::uint32_t>(items[0]), static_cast<std::uint32_t>(items[j]),
                     static_cast<std::uint32_t>(items[j + 1])};
          TriangleOrigin o;
          o.tube = tube;
          mesh.add_triangle(t, o);
        }
      }
    }
    if (is_vertex) vertices_read = true;
  }
  body.finish();
  // Faces that came before the vertices are checked now.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (auto v : mesh.triangles[t])
      if (v >= mesh.positions.size())
        throw ReadError{fmt::format("triangle {} refers to vertex {} but there are {} vertices", t, v,
                                    mesh.positions.size())};
  return mesh;
}

Mesh read_ply_or_throw(std::string_view bytes) {
  PlyHeader header = read_ply_header(bytes);
  return read_ply_body(bytes, header);
}

// ---------------------------------------------------------------- OBJ reader

Mesh read_obj_or_throw(std::string_view text) {
  Mesh mesh;
  std::size_t pos = 0, line = 0;
  std::size_t normals = 0, texcoords = 0;
  std::map<std::string, std::uint32_t, std::less<>> groups;
  std::optional<std::uint32_t> current;
  bool named_group = false;
  std::uint64_t max_forward = 0;  // largest positive index seen beyond the vertices defined so far
  std::size_t max_forward_line = 0;
  std::vector<std::uint32_t> corners;
  auto fail = [&](const std::string& m) { return ReadError{fmt::format("line {}: {}", line, m)}; };
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (auto hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
    auto w = split(l);
    if (w.empty()) continue;
    if (w[0] == "v") {
      if (w.size() < 4) throw fail("a vertex needs x, y and z");
      double c[3];
      for (std::size_t k = 1; k < w.size(); ++k) {
        double v = 0;
        if (!parse_number(w[k], v)) throw fail(fmt::format("'{}' is not a number", w[k]));
        if (k <= 3) c[k - 1] = v;
      }
      if (mesh.positions.size() == std::numeric_limits<std::uint32_t>::max()) throw fail("too many vertices");
      mesh.add_vertex({c[0], c[1], c[2]}, {});
    } else if (w[0] == "vn") {
      ++normals;
    } else if (w[0] == "vt") {
      ++texcoords;
    } else if (w[0] == "g") {
      std::string name;
      for (std::size_t k = 1; k < w.size(); ++k) name += (k > 1 ? " " : "") + std::string(w[k]);
      if (name.empty()) name = "default";
      auto [it, fresh] = groups.try_emplace(name, static_cast<std::uint32_t>(mesh.tube_names.size()));
      if (fresh) mesh.tube_names.push_back(name);
      current = it->second;
      named_group = true;
    } else if (w[0] == "f") {
      if (w.size() < 4) throw fail("a face needs at least 3 vertices");
      corners.clear();
      for (std::size_t k = 1; k < w.size(); ++k) {
        // a, a/b, a/b/c or a//c; only a matters, b and c must still be well formed.
        std::string_view ref = w[k];
        std::string_view parts[3];
        std::size_t nparts = 0;
        while (true) {
          std::size_t slash = ref.find('/');
          if (nparts == 3) throw fail(fmt::format("'{}' is not a vertex reference", w[k]));
          parts[nparts++] = ref.substr(0, slash);
          if (slash == std::string_view::npos) break;
          ref.remove_prefix(slash + 1);
        }
        auto index = [&](std::string_view s, std::size_t defined, const char* what) -> std::int64_t {
          std::int64_t i = 0;
          if (!parse_number(s, i) || i == 0)
            throw fail(fmt::format("'{}' is not a valid {} index in '{}'", s, what, w[k]));
          if (i < 0) {
            if (static_cast<std::uint64_t>(-i) > defined)
              throw fail(fmt::format("{} index {} reaches before the first {}", what, i, what));
            return static_cast<std::int64_t>(defined) + i;
          }
          return i - 1;
        };
        std::int64_t v = index(parts[0], mesh.positions.size(), "vertex");
        if (nparts >= 2 && !parts[1].empty()) {
          std::int64_t t = index(parts[1], texcoords, "texture");
          if (static_cast<std::uint64_t>(t) >= texcoords) throw fail(fmt::format("no texture coordinate {}", t + 1));
        }
        if (nparts == 3) {
          std::int64_t n = index(parts[2], normals, "normal");
          if (static_cast<std::uint64_t>(n) >= normals) throw fail(fmt::format("no normal {}", n + 1));
        }
        if (v > std::numeric_limits<std::uint32_t>::max()) throw fail(fmt::format("vertex index {} too large", v + 1));
        if (static_cast<std::uint64_t>(v) >= mesh.positions.size() && static_cast<std::uint64_t>(v) >= max_forward) {
          max_forward = static_cast<std::uint64_t>(v) + 1;
          max_forward_line = line;
        }
        corners.push_back(static_cast<std::uint32_t>(v));
      }
      if (!current) {
        current = static_cast<std::uint32_t>(mesh.tube_names.size());
        groups.try_emplace("default", *current);
        mesh.tube_names.push_back("default");
      }
      TriangleOrigin o;
      o.tube = *current;
      for (std::size_t j = 1; j + 1 < corners.size(); ++j) mesh.add_triangle({corners[0], corners[j], corners[j + 1]}, o);
    }
    // Everything else (o, s, l, p, usemtl, mtllib, ...) does not shape the surface.
  }
  if (max_forward > mesh.positions.size())
    throw ReadError{fmt::format("line {}: vertex index {} but the file has {} vertices", max_forward_line,
                                max_forward, mesh.positions.size())};
  if (!named_group) mesh.tube_names.clear();
  return mesh;
}

}  // namespace

std::optional<Mesh> read_ply(std::string_view bytes, std::string& error) {
  try {
    return read_ply_or_throw(bytes);
  } catch (const ReadError& e) {
    error = e.message;
  } catch (const std::bad_alloc&) {
    error = "out of memory while reading the PLY file";
  }
  return std::nullopt;
}

std::optional<Mesh> read_obj(std::string_view text, std::string& error) {
  try {
    return read_obj_or_throw(text);
  } catch (const ReadError& e) {
    error = e.message;
  } catch (const std::bad_alloc&) {
    error = "out of memory while reading the OBJ file";
  }
  return std::nullopt;
}

}  // namespace sdl
