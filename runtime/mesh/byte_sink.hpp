// Where a writer sends its output when it is not built in memory first:
// large outputs then stream through a small buffer (on this VM, faulting in
// a 46 MB buffer costs more than producing the bytes).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace sdl {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  // How many bytes will follow in all, said once before any, when the
  // writer knows it (a file can then be allocated in one go).
  virtual void expect(std::size_t total) { (void)total; }
  virtual void append(std::string_view bytes) = 0;
};

class StringSink final : public ByteSink {
 public:
  void expect(std::size_t total) override { s_.reserve(s_.size() + total); }
  void append(std::string_view bytes) override { s_.append(bytes); }
  std::string take() { return std::move(s_); }

 private:
  std::string s_;
};

}  // namespace sdl
