#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "compiler/import/import.hpp"
#include "import_test_helpers.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
using namespace sdl::import_test;

namespace {

const std::string kRealFile = "RS.1.2.246.352.71.4.2088656855.2404649.20110920153449.dcm";  // under ../shared/realdata

struct SynthContour {
  std::string type = "CLOSED_PLANAR";
  std::string data;  // ContourData as DICOM writes it: "x\y\z\x\y\z..."
};
struct SynthRoi {
  long number;
  std::string name;
  std::vector<SynthContour> contours;
  bool has_contour_item = true;
};

std::string ring(double z, double r, double cx = 0, int n = 8) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    double a = 2 * M_PI * i / n;
    if (!s.empty()) s += '\\';
    s += fmt::format("{}\\{}\\{}", cx + r * std::cos(a), r * std::sin(a), z);
  }
  return s;
}

std::string write_rtstruct(const TempDir& dir, const std::vector<SynthRoi>& rois, const std::string& modality = "RTSTRUCT") {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  ds->putAndInsertString(DCM_SOPClassUID, UID_RTStructureSetStorage);
  ds->putAndInsertString(DCM_SOPInstanceUID, "1.2.3.4.5");
  ds->putAndInsertString(DCM_Modality, modality.c_str());
  ds->putAndInsertString(DCM_StructureSetLabel, "synthetic");
  long k = 0;
  for (const auto& r : rois) {
    DcmItem* item = nullptr;
    ds->findOrCreateSequenceItem(DCM_StructureSetROISequence, item, -2);
    item->putAndInsertString(DCM_ROINumber, std::to_string(r.number).c_str());
    item->putAndInsertString(DCM_ROIName, r.name.c_str());
    if (!r.has_contour_item) continue;
    DcmItem* rc = nullptr;
    ds->findOrCreateSequenceItem(DCM_ROIContourSequence, rc, -2);
    rc->putAndInsertString(DCM_ReferencedROINumber, std::to_string(r.number).c_str());
    for (const auto& c : r.contours) {
      DcmItem* ci = nullptr;
      rc->findOrCreateSequenceItem(DCM_ContourSequence, ci, -2);
      ci->putAndInsertString(DCM_ContourGeometricType, c.type.c_str());
      ci->putAndInsertString(DCM_ContourData, c.data.c_str());
    }
    ++k;
  }
  std::string path = dir / "rs.dcm";
  ff.saveFile(path.c_str(), EXS_LittleEndianExplicit);
  return path;
}

}  // namespace

TEST_CASE("the real RTSTRUCT sample imports every non-empty ROI", "[import][rtstruct][realdata]") {
  const auto real = test::realdata(kRealFile);
  if (!real) return;
  DiagnosticEngine diags;
  auto out = import_contours(*real, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  CHECK_FALSE(diags.has_errors());
  // README: BODY 92 slices, Bladder 21, Rectum 40, PTV 20, femoral heads 18 and 19; one contour a slice.
  std::map<std::string, std::size_t> want = {{"BODY", 92},           {"Bladder", 21}, {"Rectum", 40},
                                             {"PTV", 20},            {"Femoral Head RT", 18},
                                             {"Femoral Head Lt", 19}};
  CHECK(out->size() == want.size());
  for (const auto& [name, n] : want) {
    const auto* s = find(*out, name);
    REQUIRE(s);
    CHECK(s->sections == n);
    CHECK(s->contours == n);
    CHECK(s->units == "mm");
  }
  const auto* body = find(*out, "BODY");
  REQUIRE(body);
  std::size_t lo = SIZE_MAX, hi = 0;
  double prev_z = -1e300;
  for (const auto& sec : body->file.sections) {
    REQUIRE(sec.contours.size() == 1);
    const auto& c = sec.contours[0];
    lo = std::min(lo, c.points.size());
    hi = std::max(hi, c.points.size());
    CHECK(c.name.text == "BODY");
    double z = c.points[0].z;
    CHECK(z > prev_z);
    prev_z = z;
    CHECK(sec.name.text.rfind("z", 0) == 0);
  }
  CHECK(lo >= 470);  // README: 482..602 points a contour, less the repeats dropped
  CHECK(hi <= 602);
  CHECK(body->header.size() >= 4);
  CHECK(find(*out, "Femoral Head Lt")->file.sections[0].contours[0].name.text == "Femoral_Head_Lt");
  // The ten empty ROIs are named in one warning.
  CHECK(has_message(diags, DiagKind::ImportSkipped, "10 ROIs have no usable contour"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "CTV"));

  SECTION("--roi selects one, by its name or its SDL name") {
    DiagnosticEngine d2;
    auto one = import_contours(*real, ImportFormat::RtStruct, {"Femoral_Head_Lt"}, d2);
    REQUIRE(one);
    REQUIRE(one->size() == 1);
    CHECK((*one)[0].name == "Femoral Head Lt");
    CHECK(d2.warning_count() == 0);
  }
  SECTION("--roi of an empty ROI is an error") {
    DiagnosticEngine d3;
    CHECK_FALSE(import_contours(*real, ImportFormat::RtStruct, {"CTV"}, d3));
    CHECK(has_message(d3, DiagKind::ImportError, "no ROI with a usable contour"));
  }
}

TEST_CASE("a synthetic RTSTRUCT: planes, several contours, skipped types", "[import][rtstruct]") {
  TempDir dir;
  // A keyhole at z=0: square 0..10 with hole 3..7 joined at (0,5)-(3,5).
  std::string keyhole = "0\\0\\0\\10\\0\\0\\10\\10\\0\\0\\10\\0\\0\\5\\0\\3\\5\\0\\3\\7\\0\\7\\7\\0\\7\\3\\0\\3\\3\\0\\3\\5\\0\\0\\5\\0";
  std::vector<SynthRoi> rois = {
      {1, "Organ A", {{"CLOSED_PLANAR", ring(2.5, 1, 20)}, {"CLOSED_PLANAR", ring(2.5, 3)},
                      {"CLOSED_PLANAR", ring(2.505, 0.5, -20)},  // within the 0.01 mm plane tolerance
                      {"CLOSED_PLANAR", ring(0.004, 2)}, {"POINT", "1\\2\\3"}, {"OPEN_PLANAR", ring(5, 1)}}},
      {2, "Holey", {{"CLOSED_PLANAR", keyhole}}},
      {3, "Nothing", {}, false},
  };
  auto path = write_rtstruct(dir, rois);
  DiagnosticEngine diags;
  auto out = import_contours(path, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  REQUIRE(out->size() == 2);
  const auto& a = *find(*out, "Organ A");
  REQUIRE(a.sections == 2);
  CHECK(a.file.sections[0].name.text == "z0.004");
  CHECK(a.file.sections[1].name.text == "z2.5");
  REQUIRE(a.file.sections[1].contours.size() == 3);
  // The larger ring takes the plain name.
  CHECK(a.file.sections[1].contours[0].name.text == "Organ_A");
  CHECK(a.file.sections[1].contours[0].points[0].x == Approx(3));
  CHECK(a.file.sections[1].contours[1].name.text == "Organ_A_2");
  CHECK(a.file.sections[1].contours[2].name.text == "Organ_A_3");
  CHECK(a.file.sections[1].contours[2].points[0].z == 2.505);
  CHECK(has_message(diags, DiagKind::ImportSkipped, "1 POINT contour skipped"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "1 OPEN_PLANAR contour skipped"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "ROI 'Nothing' has no usable contour"));

  const auto& h = *find(*out, "Holey");
  REQUIRE(h.sections == 1);
  REQUIRE(h.file.sections[0].contours.size() == 2);
  CHECK(h.file.sections[0].contours[0].points.size() == 5);  // outer square + the channel's foot
  CHECK(h.file.sections[0].contours[1].name.text == "Holey_2");
  CHECK(has_message(diags, DiagKind::ImportKeyhole, "ROI 'Holey': 1 keyhole contour split"));
  CHECK(h.header.back().find("keyhole") != std::string::npos);
}

TEST_CASE("malformed RTSTRUCT files are errors with no result", "[import][rtstruct]") {
  TempDir dir;
  SECTION("ContourData not a multiple of 3") {
    auto path = write_rtstruct(dir, {{1, "A", {{"CLOSED_PLANAR", "1\\2\\3\\4"}}}});
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(path, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "ROI 'A', ContourSequence item 1: ContourData holds 4 numbers"));
  }
  SECTION("not a number") {
    auto path = write_rtstruct(dir, {{1, "A", {{"CLOSED_PLANAR", "1\\x\\3"}}}});
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(path, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "ContourData is not a list of decimal numbers"));
  }
  SECTION("another modality") {
    auto path = write_rtstruct(dir, {{1, "A", {{"CLOSED_PLANAR", ring(0, 1)}}}}, "CT");
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(path, ImportFormat::RtStruct, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "Modality is 'CT'"));
  }
  SECTION("not DICOM at all") {
    auto path = dir.file("junk.dcm", "this is not a DICOM file\n");
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(path, ImportFormat::RtStruct, {}, d));
    CHECK(d.has_errors());
  }
  SECTION("contours off the axial plane") {
    auto path = write_rtstruct(dir, {{1, "A", {{"CLOSED_PLANAR", "0\\0\\0\\1\\0\\1\\1\\1\\2"}, {"CLOSED_PLANAR", ring(1, 1)}}}});
    DiagnosticEngine d;
    auto out = import_contours(path, ImportFormat::Auto, {}, d);
    REQUIRE(out);
    CHECK(has_message(d, DiagKind::ImportSkipped, "1 contour not in a plane of constant z"));
  }
  SECTION("a missing file") {
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(dir / "nope.dcm", ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::IoError, "nope.dcm"));
  }
}
