// The workloads of issue 13 (bench/workloads.hpp: tube, tree, bundle), each
// by name and anonymous under --infer=auto, compiled to a checked binary PLY
// by the sdlc binary as a child process: whole-process wall time, CPU time
// (user + system) and peak resident memory (wait4's ru_maxrss), median of
// --runs, and the median run's --time-passes table with --phases. MB are
// 10^6 bytes, for the peak as for the file, so that the ratio is of bytes.
//
// --pause S sleeps S seconds before each run: a compile as a user meets it,
// alone. Back to back, each run gets the pages the run before gave back,
// still backed by the host; after a pause (4 s on the 2-core VM of the
// README; after 1-2 s only some runs) the guest has given them back, and a
// first touch costs about 1.6 ms a MB of huge pages instead of 0.1.
//
//   workload_driver [--sdlc PATH] [--runs N] [--only tube|tree|bundle] [--phases]
//                   [--pause S] [--write DIR]   (--write: only write the six SDL files)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "bench/workloads.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int status = -1;
  double wall = 0, cpu = 0, peak_mb = 0;
  std::string err;  // the child's standard error
};

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6; }

// One child process, its standard error captured to a file.
Run run_child(const std::vector<std::string>& argv, const fs::path& err_file) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(stdout);  // else the child's freopen writes our buffered lines again
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(err_file.c_str(), "w", stderr)) ::_exit(127);
    if (!std::freopen("/dev/null", "w", stdout)) ::_exit(127);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  Run r;
  int status = 0;
  rusage use{};
  ::wait4(pid, &status, 0, &use);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = seconds(use.ru_utime) + seconds(use.ru_stime);
  r.peak_mb = static_cast<double>(use.ru_maxrss) * 1024.0 / 1e6;  // ru_maxrss is in KiB on Linux
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

std::string default_sdlc(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  const fs::path here = ec ? fs::path(argv0).parent_path() : self.parent_path();
  return (here / ".." / "sdlc").lexically_normal().string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string sdlc = default_sdlc(argv[0]), only, write_dir;
  int runs = 3;
  double pause = 0;
  bool phases = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--phases") phases = true;
    else if (i + 1 < argc && a == "--sdlc") sdlc = argv[++i];
    else if (i + 1 < argc && a == "--runs") runs = std::max(1, std::atoi(argv[++i]));
    else if (i + 1 < argc && a == "--only") only = argv[++i];
    else if (i + 1 < argc && a == "--pause") pause = std::max(0.0, std::atof(argv[++i]));
    else if (i + 1 < argc && a == "--write") write_dir = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: workload_driver [--sdlc PATH] [--runs N] [--only tube|tree|bundle] [--phases] "
                   "[--pause S] [--write DIR]\n");
      return 2;
    }
  }
  struct Workload {
    const char* name;
    std::string (*make)(bool anonymous);
  };
  const Workload workloads[] = {
      {"tube", [](bool anon) { return sdl::bench::wavy_tube_workload_sdl(anon); }},
      {"tree", [](bool anon) { return sdl::bench::vessel_tree_sdl(anon); }},
      {"bundle", [](bool anon) { return sdl::bench::tube_bundle_sdl(anon); }},
  };
  const fs::path dir = write_dir.empty() ? fs::temp_directory_path() / fmt::format("sdlc_workloads_{}", ::getpid())
                                         : fs::path(write_dir);
  fs::create_directories(dir);
  if (write_dir.empty())
    fmt::print("{}; whole process, median of {} runs{}: wall s, CPU s, peak MB (x the file)\n", sdlc, runs,
               pause > 0 ? fmt::format(", each after {} s idle", pause) : std::string());
  bool failed = false;
  for (const auto& w : workloads) {
    if (!only.empty() && only != w.name) continue;
    for (const bool anon : {false, true}) {
      const std::string text = w.make(anon);
      const fs::path in = dir / fmt::format("{}_{}.sdl", w.name, anon ? "anonymous" : "named");
      std::ofstream(in, std::ios::binary) << text;
      if (!write_dir.empty()) continue;
      std::vector<std::string> args{sdlc, in.string(), "-o", (dir / "out.ply").string(), "--time-passes",
                                    "-Wno-isolated-contour"};
      if (anon) args.push_back("--infer=auto");
      std::vector<Run> got;
      for (int r = 0; r < runs; ++r) {
        if (pause > 0) std::this_thread::sleep_for(std::chrono::duration<double>(pause));
        got.push_back(run_child(args, dir / "err.txt"));
      }
      std::sort(got.begin(), got.end(), [](const Run& a, const Run& b) { return a.wall < b.wall; });
      const Run& med = got[got.size() / 2];
      const double mb = static_cast<double>(text.size()) / 1e6;
      fmt::print("{:<7} {:<14} {:6.1f} MB  wall {:7.3f}  cpu {:7.3f}  peak {:7.1f} MB ({:4.1f}x)  exit {}\n", w.name,
                 anon ? "--infer=auto" : "by name", mb, med.wall, med.cpu, med.peak_mb, med.peak_mb / mb, med.status);
      if (med.status != 0) {
        failed = true;
        fmt::print("{}\n", med.err.substr(0, 2000));
      } else if (phases) {
        fmt::print("{}", med.err);
      }
      std::fflush(stdout);
    }
  }
  if (write_dir.empty()) fs::remove_all(dir);
  return failed ? 1 : 0;
}
