// write_output: the streamed form writes what the one-block form writes, to
// a file (through the temporary and the rename) and to a stream.
#include "compiler/files.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "runtime/mesh/mesh_io.hpp"
#include "tests/support.hpp"


TEST_CASE("a streamed PLY is the PLY built in memory, in a file or on a stream", "[files]") {
  sdl::Mesh m;
  for (int i = 0; i < 30000; ++i) m.add_vertex({i * 0.5, -i * 0.25, 3.0 + i}, {});
  for (std::uint32_t i = 0; i + 2 < 30000; ++i) m.add_triangle({i, i + 1, i + 2}, {});
  m.tube_names = {"a b", ""};
  const auto path = (std::filesystem::temp_directory_path() / "sdlc_files_test.ply").string();
  for (bool dbl : {true, false})
    for (bool ascii : {false, true}) {
      sdl::PlyOptions o;
      o.double_precision = dbl;
      o.encoding = ascii ? sdl::PlyEncoding::Ascii : sdl::PlyEncoding::BinaryLittleEndian;
      const std::string whole = sdl::write_ply(m, o);
      sdl::StringSink s;
      sdl::write_ply(m, o, s);
      CHECK(s.take() == whole);
      std::ostringstream out;
      std::string error;
      CHECK(sdl::write_output("-", [&](sdl::ByteSink& k) { sdl::write_ply(m, o, k); }, out, error));
      CHECK(out.str() == whole);
      CHECK(sdl::write_output(path, [&](sdl::ByteSink& k) { sdl::write_ply(m, o, k); }, out, error));
      CHECK(sdl::test::read_file(path) == whole);
      // Replacing it with something shorter leaves no trace of the old file.
      CHECK(sdl::write_output(path, "short", out, error));
      CHECK(sdl::test::read_file(path) == "short");
    }
  std::filesystem::remove(path);
}

TEST_CASE("write_output says why it cannot write, and leaves no temporary file", "[files]") {
  const auto dir = std::filesystem::temp_directory_path() / "sdlc_files_test_dir.ply";
  std::filesystem::create_directories(dir);
  std::ostringstream out;
  std::string error;
  CHECK_FALSE(sdl::write_output(dir.string(), "bytes", out, error));
  CHECK(error == "cannot write '" + dir.string() + "': Is a directory");
  CHECK_FALSE(std::filesystem::exists(dir.parent_path() / (".sdlc_files_test_dir.ply.tmp." + std::to_string(::getpid()))));
  CHECK_FALSE(sdl::write_output("/nonexistent-sdlc-dir/x.ply", "bytes", out, error));
  CHECK(error == "cannot write '/nonexistent-sdlc-dir/x.ply': No such file or directory");
  std::filesystem::remove(dir);
}
