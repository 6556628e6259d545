// A regular file's bytes mapped read-only into memory, for the source text.
//
// Why: on a VM whose page faults cost microseconds, reading a 61 MB file into
// a fresh buffer faults and zeroes every 4 KiB page of it (15,000 faults,
// 0.20 s); a file mapping is filled from the page cache, 16 pages a fault
// (0.007 s). The text needs a NUL after its end, as a std::string has: a file
// whose size is a whole number of pages is not mapped (the byte after it
// would be off the mapping), so the zeroed tail of the last page is that NUL.
//
// A mapped file cut short by another program while it is mapped makes a
// read of the lost pages raise SIGBUS. While any mapping is alive, a handler
// turns that into a diagnostic naming the file and exit status 1 (nothing
// has been written then: the text is read only before any output), not a
// crash; a SIGBUS anywhere else keeps its default action.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace sdl {

class MappedText {
 public:
  // The file's `size` bytes (stat() said so just before), or nothing when
  // it is not worth mapping, cannot be mapped, is no longer that size, or
  // `accept` refuses the open descriptor (say, a file replaced meanwhile):
  // the caller reads it instead.
  static std::unique_ptr<MappedText> map(const std::string& path, std::size_t size,
                                         const std::function<bool(int fd)>& accept = nullptr);
  ~MappedText();
  MappedText(const MappedText&) = delete;
  MappedText& operator=(const MappedText&) = delete;

  std::string_view view() const { return {data_, size_}; }

  // Below this a read costs too little for a mapping to pay.
  static constexpr std::size_t kMinSize = std::size_t{1} << 20;

 private:
  MappedText(const char* data, std::size_t size, int slot) : data_(data), size_(size), slot_(slot) {}
  const char* data_;
  std::size_t size_;
  int slot_;  // in the SIGBUS handler's table
};

}  // namespace sdl
