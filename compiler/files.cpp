#include "compiler/files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <fcntl.h>
#include <unistd.h>

namespace sdl {

std::optional<std::string> read_input(const std::string& path, std::istream& in, std::string& error) {
  if (path == "-") {
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    return text;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = "cannot read '" + path + "': it is a directory";
    return std::nullopt;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "cannot open '" + path + "': " + std::strerror(errno);
    return std::nullopt;
  }
  // Sized from the file system when it can tell (one allocation, no copy),
  // then read to the end whatever it said: the file may be a pipe or grow.
  std::string text;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size) + 1);
  constexpr std::size_t kChunk = 1 << 20;
  while (f) {
    const std::size_t at = text.size();
    text.resize(at + std::max(kChunk, text.capacity() - at));
    f.read(text.data() + at, static_cast<std::streamsize>(text.size() - at));
    text.resize(at + static_cast<std::size_t>(f.gcount()));
  }
  if (f.bad()) {
    error = "cannot read '" + path + "': " + std::strerror(errno);
    return std::nullopt;
  }
  return text;
}

namespace {

class StreamSink final : public ByteSink {
 public:
  explicit StreamSink(std::ostream& out) : out_(out) {}
  void append(std::string_view bytes) override { out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); }

 private:
  std::ostream& out_;
};

// The temporary file, written with write(2) straight from the caller's
// bytes; removed unless commit() renames it onto the target.
class TempFileSink final : public ByteSink {
 public:
  explicit TempFileSink(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) errno_ = errno;
    created_ = fd_ >= 0;
  }
  ~TempFileSink() override {
    if (fd_ >= 0) ::close(fd_);
    if (created_ && !committed_) std::remove(path_.c_str());
  }
  bool opened() const { return created_; }
  int error() const { return errno_; }

  // Blocks reserved up front (the size stays what is written): on ext4 a
  // file with delayed allocation is flushed when renamed over an existing
  // one, which made writing a 46 MB PLY wait on the disk.
  void expect(std::size_t total) override {
#ifdef FALLOC_FL_KEEP_SIZE
    if (fd_ >= 0 && total > 0) (void)::fallocate(fd_, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(total));
#else
    (void)total;
#endif
  }
  void append(std::string_view bytes) override {
    while (fd_ >= 0 && errno_ == 0 && !bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n < 0) {
        if (errno != EINTR) errno_ = errno;
        continue;
      }
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
  }
  // Closes the file; true when every byte reached it.
  bool finish() {
    if (fd_ >= 0 && ::close(fd_) != 0 && errno_ == 0) errno_ = errno;
    fd_ = -1;
    return errno_ == 0;
  }
  void commit() { committed_ = true; }

 private:
  std::string path_;
  int fd_ = -1;
  int errno_ = 0;
  bool created_ = false, committed_ = false;
};

}  // namespace

bool write_output(const std::string& path, std::string_view bytes, std::ostream& out, std::string& error) {
  return write_output(
      path,
      [&](ByteSink& sink) {
        sink.expect(bytes.size());
        sink.append(bytes);
      },
      out, error);
}

bool write_output(const std::string& path, const std::function<void(ByteSink&)>& produce, std::ostream& out,
                  std::string& error) {
  if (path == "-") {
    StreamSink sink(out);
    produce(sink);
    out.flush();
    return static_cast<bool>(out);
  }
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // Same folder as the target, so rename() never crosses a file system.
  std::string leaf = ".";
  leaf += target.filename().string();
  leaf += ".tmp.";
  leaf += std::to_string(::getpid());
  TempFileSink sink((dir / leaf).string());
  if (!sink.opened()) {
    error = "cannot write '" + path + "': " + std::strerror(sink.error());
    return false;
  }
  produce(sink);
  if (!sink.finish()) {
    error = "cannot write '" + path + "': " + std::strerror(sink.error());
    return false;
  }
  std::error_code ec;
  fs::rename((dir / leaf), target, ec);
  if (ec) {
    error = "cannot write '" + path + "': " + ec.message();
    return false;
  }
  sink.commit();
  return true;
}

}  // namespace sdl
