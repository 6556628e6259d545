// Accuracy of correspondence inference on generated stacks with known
// correspondence (tests/passes/infer_shapes.hpp): link precision and recall
// per method and shape, and whether the compiled mesh passes the checker
// (with its genus). Usage: infer_driver [--no-compile]
#include <fmt/format.h>
#include <iostream>
#include <sstream>
#include <string>

#include "compiler/driver.hpp"
#include "runtime/correspondence/correspondence.hpp"
#include "tests/passes/infer_shapes.hpp"

using namespace sdl;

int main(int argc, char** argv) {
  const bool compile = !(argc > 1 && std::string(argv[1]) == "--no-compile");
  fmt::print("{:<8} {:<10} {:>6} {:>6} {:>8} {:>10} {:>7}  {}\n", "shape", "method", "truth", "links", "precision",
             "recall", "mesh", "genus");
  for (const auto& g : test::all_shapes()) {
    const std::string text = test::to_sdl(g);
    for (std::string method : {"mst", "cylinders", "overlap", "auto"}) {
      CorrResult r;
      if (method == "mst") r = infer_mst(g.stack);
      else if (method == "cylinders") r = infer_cylinders(g.stack);
      else if (method == "overlap") r = infer_overlap(g.stack);
      else r = choose_method(g.stack).overlap ? infer_overlap(g.stack) : infer_mst(g.stack);
      const auto s = test::score(g, r);
      std::string mesh = "-", genus;
      if (compile) {
        std::istringstream in(text);
        std::ostringstream out, err;
        const int code = run_driver({"-", "--infer=" + method, "--emit=none", "--stats"}, in, out, err);
        mesh = code == 0 ? "ok" : "FAIL";
        auto at = out.str().find("genus");
        if (at != std::string::npos) genus = out.str().substr(at, out.str().find('\n', at) - at);
      }
      if (method == "auto") method += choose_method(g.stack).overlap ? "(ovl)" : "(mst)";
      fmt::print("{:<8} {:<10} {:>6} {:>6} {:>8.1f}% {:>9.1f}% {:>7}  {}\n", g.name, method, s.truth, s.inferred,
                 100 * s.precision(), 100 * s.recall(), mesh, genus);
    }
  }
}
