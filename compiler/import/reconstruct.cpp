// Reconstruct XML series → SDL, one structure per object (trace name). The
// series file `name.ser` gives units and the default thickness; each section
// lives in `name.<n>`. A trace is stored in the coordinates of its enclosing
// <Transform>, whose polynomial maps section coordinates to those, so its
// points are placed by the transform's inverse.
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "compiler/import/detail.hpp"

namespace sdl::import_detail {
namespace {

namespace fs = std::filesystem;
namespace pt = boost::property_tree;

std::string trim(std::string_view s) {
  std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  std::size_t e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::optional<double> parse_double(std::string_view s) {
  std::string t = trim(s);
  double v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || t.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Whitespace-separated numbers; nullopt on anything else.
std::optional<std::vector<double>> parse_numbers(std::string_view s) {
  std::vector<double> out;
  std::istringstream in{std::string(s)};
  std::string tok;
  while (in >> tok) {
    auto v = parse_double(tok);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

std::string attr(const pt::ptree& node, const char* name) {
  if (auto a = node.get_child_optional("<xmlattr>"))
    if (auto v = a->get_optional<std::string>(name)) return *v;
  return {};
}

bool has_attr(const pt::ptree& node, const char* name) {
  auto a = node.get_child_optional("<xmlattr>");
  return a && a->get_child_optional(name);
}

std::string units_of(const std::string& s) {
  static const std::map<std::string, std::string> known = {
      {"microns", "um"}, {"micrometers", "um"}, {"nanometers", "nm"}, {"millimeters", "mm"},
      {"centimeters", "cm"}, {"meters", "m"}, {"inches", "in"}, {"feet", "ft"}};
  auto f = known.find(s);
  return f == known.end() ? s : f->second;
}

// Parses a whole XML file; reports the line of a syntax error.
std::optional<pt::ptree> read_xml_file(const std::string& path, Reporter& rep, DiagnosticEngine& diags) {
  auto text = read_file(path, diags);
  if (!text) return std::nullopt;
  // Reconstruct writes a DOCTYPE with no internal subset; the parser skips it.
  std::istringstream in(*text);
  pt::ptree tree;
  try {
    pt::read_xml(in, tree);
  } catch (const pt::xml_parser_error& e) {
    rep.error("{}: line {}: malformed XML: {}", fs::path(path).filename().string(), e.line(), e.message());
    return std::nullopt;
  }
  return tree;
}

struct ObjectStats {
  std::size_t open = 0;
  bool transformed = false;
};

// Read: the series file, its folder, or one of its section files names the series.
std::optional<fs::path> find_series(const std::string& input, DiagnosticEngine& diags) {
  std::error_code ec;
  fs::path ser(input);
  if (fs::is_directory(ser, ec)) {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(ser, ec))
      if (e.path().extension() == ".ser") found.push_back(e.path());
    if (found.size() != 1) {
      Reporter rep(diags, input);
      rep.error("expected one Reconstruct series file (*.ser) in the folder, found {}", found.size());
      return std::nullopt;
    }
    ser = found.front();
  } else if (ser.extension() != ".ser") {
    std::string ext = ser.extension().string();
    if (ext.size() > 1 && std::all_of(ext.begin() + 1, ext.end(), [](unsigned char c) { return std::isdigit(c); }))
      ser.replace_extension(".ser");
  }
  return ser;
}

// What the series file says: its units and the sections' default thickness.
struct Series {
  std::string units;
  double default_thickness = 0;
};

std::optional<Series> read_series(const fs::path& ser, Reporter& rep, DiagnosticEngine& diags) {
  auto series = read_xml_file(ser.string(), rep, diags);
  if (!series) return std::nullopt;
  auto root = series->get_child_optional("Series");
  if (!root) {
    std::string first = series->empty() ? std::string("nothing") : "<" + series->front().first + ">";
    rep.error("not a Reconstruct series: the root element is {}, expected <Series>", first);
    return std::nullopt;
  }
  Series out;
  out.units = attr(*root, "units");
  if (has_attr(*root, "defaultThickness")) {
    auto t = parse_double(attr(*root, "defaultThickness"));
    if (!t || *t < 0) {
      rep.error("<Series defaultThickness=\"{}\">: expected a non-negative number", attr(*root, "defaultThickness"));
      return std::nullopt;
    }
    out.default_thickness = *t;
  }
  return out;
}

// Section files: <stem>.<n> next to the series, by number.
std::map<long long, fs::path> section_files(const fs::path& ser) {
  std::error_code ec;
  std::string stem = ser.stem().string();
  fs::path dir = ser.has_parent_path() ? ser.parent_path() : fs::path(".");
  std::map<long long, fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string leaf = e.path().filename().string();
    if (leaf.size() <= stem.size() + 1 || leaf.compare(0, stem.size() + 1, stem + ".") != 0) continue;
    std::string num = leaf.substr(stem.size() + 1);
    if (num.size() > 12 || !std::all_of(num.begin(), num.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    files.emplace(std::stoll(num), e.path());
  }
  return files;
}

// Place: a <Transform>'s polynomial, from its coefficients and dim (or, without dim,
// the smallest that holds them); nullopt after an error.
std::optional<PolyTransform> read_transform(const pt::ptree& node, const std::string& where, Reporter& srep) {
  PolyTransform tf;
  auto xs = parse_numbers(attr(node, "xcoef"));
  auto ys = parse_numbers(attr(node, "ycoef"));
  if (!xs || !ys || xs->size() > 6 || ys->size() > 6) {
    srep.error("{}xcoef/ycoef: expected up to 6 numbers each, found \"{}\" and \"{}\"",
               where, trim(attr(node, "xcoef")), trim(attr(node, "ycoef")));
    return std::nullopt;
  }
  tf.a.fill(0);
  tf.b.fill(0);
  std::copy(xs->begin(), xs->end(), tf.a.begin());
  std::copy(ys->begin(), ys->end(), tf.b.begin());
  if (xs->empty() && ys->empty()) tf.a = {0, 1, 0, 0, 0, 0}, tf.b = {0, 0, 1, 0, 0, 0};
  if (has_attr(node, "dim")) {
    auto d = parse_double(attr(node, "dim"));
    if (!d || *d < 0 || *d > 6 || *d != std::floor(*d)) {
      srep.error("{}dim=\"{}\": expected an integer from 0 to 6", where, attr(node, "dim"));
      return std::nullopt;
    }
    tf.dim = static_cast<int>(*d);
  } else {
    bool nonlinear = std::any_of(tf.a.begin() + 3, tf.a.end(), [](double c) { return c != 0; }) ||
                     std::any_of(tf.b.begin() + 3, tf.b.end(), [](double c) { return c != 0; });
    bool identity = tf.a == std::array<double, 6>{0, 1, 0, 0, 0, 0} && tf.b == std::array<double, 6>{0, 0, 1, 0, 0, 0};
    tf.dim = identity ? 0 : nonlinear ? 6 : 3;
  }
  return tf;
}

// Read and place: a trace's "x y, x y, ..." points, each mapped to section
// coordinates by the inverse of its transform, at height z; nullopt after an error.
std::optional<std::vector<ast::Point>> read_points(const std::string& raw, const PolyTransform& tf, double z,
                                                   const std::string& at, Reporter& srep) {
  std::vector<ast::Point> pts;
  std::size_t pos = 0, k = 0;
  while (pos <= raw.size()) {
    std::size_t comma = raw.find(',', pos);
    std::string item = trim(std::string_view(raw).substr(pos, comma == std::string::npos ? raw.npos : comma - pos));
    pos = comma == std::string::npos ? raw.size() + 1 : comma + 1;
    if (item.empty()) continue;
    ++k;
    auto xy = parse_numbers(item);
    if (!xy || xy->size() != 2) {
      srep.error("{}: point {} '{}' is not a pair of numbers", at, k, item);
      return std::nullopt;
    }
    auto p = tf.inverse((*xy)[0], (*xy)[1]);
    if (!p) {
      srep.error("{}: point {} cannot be mapped through the inverse of its transform", at, k);
      return std::nullopt;
    }
    pts.push_back(ast::Point{(*p)[0], (*p)[1], z, {}});
  }
  return pts;
}

// What the section files hold, gathered file by file.
struct Traces {
  explicit Traces(std::string select) : builder(std::move(select)) {}
  StackBuilder builder;
  std::map<std::string, ObjectStats> stats;
  std::set<std::string> domains;
  std::set<double> thicknesses;
  double z = 0;  // of the section before
  long long prev = 0;
  bool first = true;
};

// Validate: the closed traces under one parent that are wanted and make
// polygons go to the builder; open ones are counted, image domains noted.
void read_contours(Traces& T, const pt::ptree& parent, const PolyTransform& tf, const std::string& where, bool domain,
                   long long index, double z, Reporter& srep) {
  std::size_t cnum = 0;
  for (const auto& [tag, node] : parent) {
    if (tag != "Contour") continue;
    ++cnum;
    std::string name = attr(node, "name");
    std::string at = fmt::format("{}<Contour name=\"{}\"> {}", where, name, cnum);
    if (domain) {  // the image's outline, in pixels: not a traced object
      T.domains.insert(name);
      continue;
    }
    T.builder.declare(name);
    if (!T.builder.wanted(name)) continue;
    if (attr(node, "closed") != "true") {
      ++T.stats[name].open;
      continue;
    }
    auto pts = read_points(attr(node, "points"), tf, z, at, srep);
    if (!pts) continue;
    if (tf.dim != 0) T.stats[name].transformed = true;
    clean_polygon(*pts);
    if (auto why = degenerate(*pts); !why.empty()) {
      srep.skipped("{}: a closed trace with {} cannot be a contour", at, why);
      continue;
    }
    T.builder.add(name, static_cast<double>(index), section_name_index(index), std::move(*pts));
  }
}

// One section file: its thickness and height, then the traces of each
// <Transform> and those outside any.
void read_section(Traces& T, long long index, const fs::path& file, double default_thickness,
                  DiagnosticEngine& diags) {
  Reporter srep(diags, file.string());
  auto tree = read_xml_file(file.string(), srep, diags);
  if (!tree) return;
  auto section = tree->get_child_optional("Section");
  if (!section) {
    srep.error("not a Reconstruct section: expected a <Section> root element");
    return;
  }
  double thickness = default_thickness;
  if (has_attr(*section, "thickness")) {
    auto t = parse_double(attr(*section, "thickness"));
    if (!t || *t < 0) {
      srep.error("<Section thickness=\"{}\">: expected a non-negative number", attr(*section, "thickness"));
      return;
    }
    thickness = *t;
  }
  T.thicknesses.insert(thickness);
  // z(first) = n x t(first); afterwards each step of the number adds that section's thickness.
  T.z = T.first ? static_cast<double>(index) * thickness : T.z + static_cast<double>(index - T.prev) * thickness;
  T.first = false;
  T.prev = index;
  const double z = T.z;
  std::size_t tnum = 0;
  for (const auto& [tag, node] : *section) {
    if (tag != "Transform") continue;
    ++tnum;
    std::string where = fmt::format("<Transform> {}, ", tnum);
    auto tf = read_transform(node, where, srep);
    if (!tf) continue;
    bool domain = node.get_child_optional("Image").has_value();
    read_contours(T, node, *tf, where, domain, index, z, srep);
  }
  read_contours(T, *section, PolyTransform{}, "", false, index, z, srep);  // traces outside any <Transform>
}

// Emit: each structure's header lines say where it came from and how it was placed.
void describe_origin(std::vector<ImportedStructure>& out, const Traces& T, const fs::path& ser, std::size_t files,
                     const std::string& series_units, const std::string& units) {
  for (auto& s : out) {
    s.header.push_back(fmt::format("imported by sdlc from {} (Reconstruct series, {} section files)",
                                   ser.filename().string(), files));
    s.header.push_back(fmt::format("object '{}': contours named {}", s.name, sdl_name(s.name)));
    s.header.push_back(series_units.empty() ? std::string("units: not stated by the series")
                                            : fmt::format("units: {} (series units \"{}\")", units, series_units));
    if (T.thicknesses.size() == 1) {
      s.header.push_back(fmt::format("sections: named s<number>; z = number x thickness {} {}",
                                     number(*T.thicknesses.begin()), units));
      s.section_thickness = *T.thicknesses.begin();
    }
    else
      s.header.push_back("sections: named s<number>; z adds each section's thickness");
    auto st = T.stats.find(s.name);
    s.header.push_back(st != T.stats.end() && st->second.transformed
                           ? "trace points mapped to section coordinates by the inverse of their <Transform>"
                           : "all transforms of its traces are the identity");
    if (!T.domains.empty())
      s.header.push_back(fmt::format("image domain traces left out: {}", fmt::join(T.domains, ", ")));
  }
}

}  // namespace

Result import_reconstruct(const std::string& input, const ImportOptions& options, DiagnosticEngine& diags) {
  auto ser = find_series(input, diags);
  if (!ser) return std::nullopt;
  Reporter rep(diags, ser->string());
  auto series = read_series(*ser, rep, diags);
  if (!series) return std::nullopt;
  const auto files = section_files(*ser);
  if (files.empty()) {
    rep.error("no section files '{}.<n>' next to the series", ser->stem().string());
    return std::nullopt;
  }

  Traces T(options.select);
  for (const auto& [index, file] : files) {
    if (rep.stop()) break;
    read_section(T, index, file, series->default_thickness, diags);
  }
  if (rep.failed()) return std::nullopt;
  for (const auto& [name, st] : T.stats)
    if (st.open)
      rep.skipped("object '{}': {} open trace{} skipped; only closed traces make surfaces", name, st.open,
                  st.open == 1 ? "" : "s");

  std::string units = units_of(series->units);
  auto out = T.builder.build(rep, "object", units);
  if (rep.failed()) return std::nullopt;
  describe_origin(out, T, *ser, files.size(), series->units, units);
  return out;
}

}  // namespace sdl::import_detail
