// DICOM RT Structure Set → SDL, one structure per ROI. Names come from
// StructureSetROISequence, polygons from ROIContourSequence; a section is a
// plane of constant z (patient coordinates, mm). Keyhole contours, which some
// planning systems use to draw a hole, are split so that the hole is a nested
// contour as SDL expects. Built as the module sdlc-dicom.so (plugin.hpp).
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "compiler/import/dicom/plugin.hpp"

namespace sdl::import_detail {
namespace {

constexpr double kPlaneTolerance = 0.01;    // mm: contours this close in z share a section
constexpr double kKeyholeTolerance = 1e-3;  // mm: channel points this close are the same point

struct RoiStats {
  std::size_t number = 0;
  std::size_t keyholes = 0;
  std::size_t repeats = 0;
};

std::string get_string(DcmItem* item, const DcmTagKey& tag) {
  OFString s;
  if (item->findAndGetOFString(tag, s).bad()) return {};
  std::string r = s.c_str();
  while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
  while (!r.empty() && r.front() == ' ') r.erase(r.begin());
  return r;
}

std::optional<long> get_integer(DcmItem* item, const DcmTagKey& tag) {
  Sint32 v = 0;
  if (item->findAndGetSint32(tag, v).bad()) return std::nullopt;
  return v;
}

// Read: the file as a DICOM data set that is an RT Structure Set; null after an error.
DcmDataset* read_dataset(DcmFileFormat& ff, const std::string& path, Reporter& rep) {
  OFCondition cond = ff.loadFile(OFFilename(path.c_str()));
  if (cond.bad()) {
    rep.error("cannot read as DICOM: {}", cond.text());
    return nullptr;
  }
  DcmDataset* ds = ff.getDataset();
  std::string modality = get_string(ds, DCM_Modality);
  if (modality != "RTSTRUCT") {
    rep.error("not an RT Structure Set (Modality is '{}', expected 'RTSTRUCT')", modality);
    return nullptr;
  }
  return ds;
}

// Read: the ROIs' names by number (StructureSetROISequence), each declared to
// the builder; nullopt when the sequence is missing.
std::optional<std::map<long, std::string>> read_roi_names(DcmDataset* ds, StackBuilder& builder, Reporter& rep) {
  DcmSequenceOfItems* rois = nullptr;
  if (ds->findAndGetSequence(DCM_StructureSetROISequence, rois).bad() || !rois) {
    rep.error("StructureSetROISequence (3006,0020) is missing");
    return std::nullopt;
  }
  std::map<long, std::string> roi_names;
  for (unsigned long i = 0; i < rois->card(); ++i) {
    DcmItem* it = rois->getItem(i);
    auto number = get_integer(it, DCM_ROINumber);
    if (!number) {
      rep.error("StructureSetROISequence item {}: ROINumber (3006,0022) is missing", i + 1);
      continue;
    }
    std::string name = get_string(it, DCM_ROIName);
    if (name.empty()) name = fmt::format("ROI{}", *number);
    if (!roi_names.emplace(*number, name).second) {
      rep.error("StructureSetROISequence item {}: ROINumber {} is used twice", i + 1, *number);
      continue;
    }
    builder.declare(name);
  }
  return roi_names;
}

// Read: one contour's ContourData as points; nullopt after an error.
std::optional<std::vector<ast::Point>> read_contour_data(DcmItem* c, const std::string& roi, unsigned long j,
                                                         Reporter& rep) {
  auto where = [&] { return fmt::format("ROI '{}', ContourSequence item {}", roi, j + 1); };
  DcmElement* el = nullptr;
  if (c->findAndGetElement(DCM_ContourData, el).bad() || !el) {
    rep.error("{}: ContourData (3006,0050) is missing", where());
    return std::nullopt;
  }
  OFVector<Float64> v;
  auto* dsel = dynamic_cast<DcmDecimalString*>(el);
  OFCondition vc = dsel ? dsel->getFloat64Vector(v) : EC_IllegalCall;
  if (vc.bad()) {
    rep.error("{}: ContourData is not a list of decimal numbers ({})", where(), vc.text());
    return std::nullopt;
  }
  if (v.size() % 3 != 0) {
    rep.error("{}: ContourData holds {} numbers, not a multiple of 3 (x, y, z)", where(), v.size());
    return std::nullopt;
  }
  std::vector<ast::Point> pts;
  bool finite = true;
  for (std::size_t k = 0; k + 2 < v.size(); k += 3) {
    if (!std::isfinite(v[k]) || !std::isfinite(v[k + 1]) || !std::isfinite(v[k + 2])) finite = false;
    pts.push_back(ast::Point{v[k], v[k + 1], v[k + 2], {}});
  }
  if (!finite) {
    rep.error("{}: ContourData holds a value that is not a finite number", where());
    return std::nullopt;
  }
  return pts;
}

// One ROI's contours: the planar loops by z, and how many were left out and why.
struct RoiContours {
  std::map<std::string, std::size_t> other_types;
  std::size_t not_axial = 0, too_small = 0;
  std::vector<std::pair<double, std::vector<ast::Point>>> planar;
};

// Validate: closed planar contours of constant z, cleaned and split at
// keyholes into loops that make polygons.
RoiContours read_roi_contours(DcmSequenceOfItems* cs, const std::string& roi, RoiStats& st, Reporter& rep) {
  RoiContours out;
  auto& other_types = out.other_types;
  auto& not_axial = out.not_axial;
  auto& too_small = out.too_small;
  auto& planar = out.planar;
  for (unsigned long j = 0; j < cs->card() && !rep.stop(); ++j) {
    DcmItem* c = cs->getItem(j);
    std::string type = get_string(c, DCM_ContourGeometricType);
    if (type != "CLOSED_PLANAR") {
      ++other_types[type.empty() ? std::string("(no ContourGeometricType)") : type];
      continue;
    }
    auto read = read_contour_data(c, roi, j, rep);
    if (!read) continue;
    std::vector<ast::Point>& pts = *read;
    if (pts.empty()) {
      ++too_small;
      continue;
    }
    auto [lo, hi] = std::minmax_element(pts.begin(), pts.end(),
                                        [](const ast::Point& p, const ast::Point& q) { return p.z < q.z; });
    if (hi->z - lo->z > kPlaneTolerance) {
      ++not_axial;
      continue;
    }
    double z = pts.front().z;
    st.repeats += clean_polygon(pts);
    auto loops = split_keyholes(pts, kKeyholeTolerance);
    if (loops.size() > 1) ++st.keyholes;
    if (loops.empty()) ++too_small;
    for (auto& l : loops) {
      if (degenerate(l).empty())
        planar.emplace_back(z, std::move(l));
      else
        ++too_small;
    }
  }
  return out;
}

// What was left out of one ROI, and the keyholes split.
void report_left_out(const RoiContours& rc, const std::string& roi, const RoiStats& st, Reporter& rep) {
  for (auto& [type, n] : rc.other_types)
    rep.skipped("ROI '{}': {} {} contour{} skipped; only CLOSED_PLANAR contours make surfaces", roi, n, type,
                n == 1 ? "" : "s");
  if (rc.not_axial)
    rep.skipped("ROI '{}': {} contour{} not in a plane of constant z skipped", roi, rc.not_axial,
                rc.not_axial == 1 ? "" : "s");
  if (rc.too_small)
    rep.skipped("ROI '{}': {} contour{} with fewer than 3 distinct points or no area skipped", roi, rc.too_small,
                rc.too_small == 1 ? "" : "s");
  if (st.keyholes)
    rep.report(DiagKind::ImportKeyhole, "ROI '{}': {} keyhole contour{} split into outer contours and holes", roi,
               st.keyholes, st.keyholes == 1 ? "" : "s");
}

// Place: sorted by z, a new plane (section) wherever z moves by more than the tolerance.
void add_planes(StackBuilder& builder, const std::string& roi,
                std::vector<std::pair<double, std::vector<ast::Point>>>& planar) {
  std::stable_sort(planar.begin(), planar.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  double plane_z = 0;
  for (std::size_t k = 0; k < planar.size(); ++k) {
    if (k == 0 || planar[k].first - plane_z > kPlaneTolerance) plane_z = planar[k].first;
    builder.add(roi, plane_z, section_name_z(plane_z), std::move(planar[k].second));
  }
}

// One item of ROIContourSequence: the ROI it belongs to, then its contours.
void read_roi_item(DcmItem* it, unsigned long i, const std::map<long, std::string>& roi_names,
                   StackBuilder& builder, std::map<std::string, RoiStats>& stats, Reporter& rep) {
  auto ref = get_integer(it, DCM_ReferencedROINumber);
  if (!ref) {
    rep.error("ROIContourSequence item {}: ReferencedROINumber (3006,0084) is missing", i + 1);
    return;
  }
  auto found = roi_names.find(*ref);
  if (found == roi_names.end()) {
    rep.skipped("ROIContourSequence item {} refers to ROI {}, which StructureSetROISequence does not define",
                i + 1, *ref);
    return;
  }
  const std::string& roi = found->second;
  if (!builder.wanted(roi)) return;
  auto& st = stats[roi];
  st.number = static_cast<std::size_t>(*ref);
  DcmSequenceOfItems* cs = nullptr;
  if (it->findAndGetSequence(DCM_ContourSequence, cs).bad() || !cs) return;  // an empty ROI
  RoiContours rc = read_roi_contours(cs, roi, st, rep);
  report_left_out(rc, roi, st, rep);
  add_planes(builder, roi, rc.planar);
}

// Emit: each structure's header lines say where it came from and what was fixed.
void describe_origin(std::vector<ImportedStructure>& out, std::map<std::string, RoiStats>& stats, DcmDataset* ds,
                     const std::string& path) {
  std::string label = get_string(ds, DCM_StructureSetLabel);
  std::string leaf = path.substr(path.find_last_of('/') + 1);
  for (auto& s : out) {
    const auto& st = stats[s.name];
    s.header.push_back(fmt::format("imported by sdlc from {} (DICOM RT Structure Set{})", leaf,
                                   label.empty() ? "" : ", label '" + label + "'"));
    s.header.push_back(fmt::format("ROI {} '{}': contours named {}", st.number, s.name, sdl_name(s.name)));
    s.header.push_back("units: mm, DICOM patient coordinates");
    s.header.push_back("sections: planes of constant z, named z<mm>, in increasing z");
    if (st.keyholes)
      s.header.push_back(fmt::format("{} keyhole contour{} split into outer contour and hole{}", st.keyholes,
                                     st.keyholes == 1 ? "" : "s", st.keyholes == 1 ? "" : "s"));
    if (st.repeats) s.header.push_back(fmt::format("{} repeated or closing points dropped", st.repeats));
  }
}

Result read_rtstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  Reporter rep(diags, path);
  // DCMTK would otherwise log its own warnings to stderr.
  OFLog::configure(OFLogger::OFF_LOG_LEVEL);
  DcmFileFormat ff;
  DcmDataset* ds = read_dataset(ff, path, rep);
  if (!ds) return std::nullopt;
  StackBuilder builder(options.select);
  auto roi_names = read_roi_names(ds, builder, rep);
  if (!roi_names) return std::nullopt;

  DcmSequenceOfItems* rcs = nullptr;
  if (ds->findAndGetSequence(DCM_ROIContourSequence, rcs).bad() || !rcs) {
    rep.error("ROIContourSequence (3006,0039) is missing");
    return std::nullopt;
  }
  std::map<std::string, RoiStats> stats;
  for (unsigned long i = 0; i < rcs->card() && !rep.stop(); ++i)
    read_roi_item(rcs->getItem(i), i, *roi_names, builder, stats, rep);
  if (rep.failed()) return std::nullopt;

  auto out = builder.build(rep, "ROI", "mm");
  if (rep.failed()) return std::nullopt;
  describe_origin(out, stats, ds, path);
  return out;
}

}  // namespace

}  // namespace sdl::import_detail

extern "C" __attribute__((visibility("default"))) const sdl::import_detail::DicomPlugin sdlc_dicom_plugin{
    {}, &sdl::import_detail::read_rtstruct};
