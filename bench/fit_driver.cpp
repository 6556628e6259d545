// Surface fitting on solids with known surfaces (bench/fit_shapes.hpp):
// compiles each through sdl::run_driver as `sdlc shape.sdl -o out.ply
// --fit=MODE --fit-levels=N` (in-process, SDL on standard input, PLY on
// standard output), reads the PLY back and prints, flat versus fitted, the
// area-weighted mean distance to the true surface and the volume error
// against the whole solid (and the solid between the end sections).
//
//   fit_driver [--levels N] [--caps dome|crease|smooth] [--worst]
//
// --worst: where each branching shape's Hausdorff distance is attained (stderr).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/fit_branches.hpp"
#include "bench/fit_shapes.hpp"
#include "compiler/driver.hpp"
#include "compiler/pipeline.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"

namespace {

struct Result {
  double mean = 0, volume = 0, seconds = 0;
  std::size_t triangles = 0;
  bool checked = false;
};

sdl::Mesh compile_mesh(const std::string& sdl, const std::string& name, std::vector<std::string> args, double* seconds) {
  std::istringstream in(sdl);
  std::ostringstream out, err;
  args.insert(args.begin(), {"-", "-o", "-", "--emit=ply"});
  const double w0 = sdl::wall_clock();
  const int rc = sdl::run_driver(args, in, out, err);
  if (seconds) *seconds = sdl::wall_clock() - w0;
  if (rc != 0) {
    std::fprintf(stderr, "%s: exit %d\n%s", name.c_str(), rc, err.str().c_str());
    std::exit(1);
  }
  std::string error;
  auto mesh = sdl::read_ply(out.str(), error);
  if (!mesh) {
    std::fprintf(stderr, "cannot read the PLY back: %s\n", error.c_str());
    std::exit(1);
  }
  return std::move(*mesh);
}

bool checks(const sdl::Mesh& mesh) {
  sdl::MeshCheckOptions check;
  check.allow_added_vertices = true;
  return sdl::check_mesh(mesh, check).ok();
}

// The branching shapes: two-sided Hausdorff distance near the crotch.
void branch_table(int levels, bool show_worst) {
  std::printf("\nBranching (unions of radius-1 capsules, compiled with --infer=auto --auto-bridges): two-sided "
              "Hausdorff distance to the true surface within 1.5 of the crotch height\n\n");
  std::printf("| shape | sections | flat | interpolating | approximating |\n|---|---|---|---|---|\n");
  for (const auto& shape : sdl::bench::branch_shapes()) {
    const std::string text = shape.sdl();
    std::string row = fmt::format("| {} | {} x {} |", shape.name, shape.zs.size(), shape.points);
    double flat = 0;
    for (const char* fit : {"none", "interpolating", "approximating"}) {
      const sdl::Mesh mesh = compile_mesh(text, shape.name,
                                          {"--infer=auto", "--auto-bridges", std::string("--fit=") + fit,
                                           fmt::format("--fit-levels={}", levels)},
                                          nullptr);
      sdl::bench::Worst worst;
      const double h = sdl::bench::junction_hausdorff(mesh, shape, &worst);
      if (show_worst)
        std::fprintf(stderr, "%s --fit=%s: worst %.4f at (%.3f, %.3f, %.3f) on the %s\n", shape.name.c_str(), fit,
                     worst.distance, worst.at.x, worst.at.y, worst.at.z, worst.on_mesh ? "mesh" : "true surface");
      if (flat == 0) flat = h;
      row += flat == h ? fmt::format(" {:.4f}{} |", h, checks(mesh) ? "" : " CHECK FAILED")
                       : fmt::format(" {:.4f} ({:+.0f}%){} |", h, 100 * (h / flat - 1), checks(mesh) ? "" : " CHECK FAILED");
    }
    std::printf("%s\n", row.c_str());
  }
}

Result compile(const sdl::bench::AnalyticShape& shape, const std::string& fit, int levels, const std::string& caps) {
  std::istringstream in(shape.sdl);
  std::ostringstream out, err;
  const std::vector<std::string> args = {"-", "-o", "-", "--emit=ply", "--fit=" + fit,
                                         fmt::format("--fit-levels={}", levels), "--fit-caps=" + caps};
  const double w0 = sdl::wall_clock();
  const int rc = sdl::run_driver(args, in, out, err);
  Result r;
  r.seconds = sdl::wall_clock() - w0;
  if (rc != 0) {
    std::fprintf(stderr, "%s --fit=%s: exit %d\n%s", shape.name.c_str(), fit.c_str(), rc, err.str().c_str());
    std::exit(1);
  }
  std::string error;
  const auto mesh = sdl::read_ply(out.str(), error);
  if (!mesh) {
    std::fprintf(stderr, "cannot read the PLY back: %s\n", error.c_str());
    std::exit(1);
  }
  sdl::MeshCheckOptions check;
  check.allow_added_vertices = true;
  r.checked = sdl::check_mesh(*mesh, check).ok();
  r.mean = sdl::bench::mean_distance(*mesh, shape.distance);
  r.volume = sdl::bench::mesh_volume(*mesh);
  r.triangles = mesh->triangles.size();
  return r;
}

std::string pct(double flat, double fitted) { return fmt::format("{:+.0f}%", 100 * (fitted / flat - 1)); }

}  // namespace

int main(int argc, char** argv) {
  int levels = 2;
  std::string caps = "dome";
  bool worst = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--worst")) worst = true;
    else if (!std::strcmp(argv[i], "--levels") && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--caps") && i + 1 < argc) caps = argv[++i];
    else {
      std::fprintf(stderr, "usage: fit_driver [--levels N] [--caps dome|crease|smooth] [--worst]\n");
      return 2;
    }
  }
  std::printf("levels %d, caps %s (and crease to compare); mean distance to the true surface (area-weighted), volume "
              "error against the whole solid [and against the solid between the end sections]; every mesh passed "
              "the checker unless marked\n\n",
              levels, caps.c_str());
  std::printf("| shape | sections x points | mean distance: flat | interpolating | interpolating, caps crease | "
              "approximating | volume error: flat | interpolating | interpolating, caps crease | approximating | fit "
              "time (interp.) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& shape : sdl::bench::analytic_shapes()) {
    const Result flat = compile(shape, "none", levels, caps);
    const Result interp = compile(shape, "interpolating", levels, caps);
    const Result crease = compile(shape, "interpolating", levels, "crease");
    const Result approx = compile(shape, "approximating", levels, caps);
    auto whole = [&](const Result& r) { return std::fabs(r.volume - shape.volume) / shape.volume; };
    auto err = [&](const Result& r) {
      const double sampled = std::fabs(r.volume - shape.sampled_volume) / shape.sampled_volume;
      return fmt::format("{:.3f}% [{:.3f}%]", 100 * whole(r), 100 * sampled);
    };
    auto dist = [&](const Result& r) { return fmt::format("{:.4f} ({})", r.mean, pct(flat.mean, r.mean)); };
    auto vol = [&](const Result& r) { return fmt::format("{} ({})", err(r), pct(whole(flat), whole(r))); };
    const bool ok = flat.checked && interp.checked && crease.checked && approx.checked;
    std::printf("| %s | %zu x %zu | %.4f | %s | %s | %s | %s | %s | %s | %s | %.3f s%s |\n", shape.name.c_str(),
                shape.sections, shape.points, flat.mean, dist(interp).c_str(), dist(crease).c_str(),
                dist(approx).c_str(), err(flat).c_str(), vol(interp).c_str(), vol(crease).c_str(),
                vol(approx).c_str(), interp.seconds - flat.seconds, ok ? "" : " CHECK FAILED");
  }
  branch_table(levels, worst);
  return 0;
}
