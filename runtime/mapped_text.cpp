#include "runtime/mapped_text.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>

namespace sdl {
namespace {

// The live mappings, read by the signal handler: fixed slots of atomics, so
// the handler needs no lock and no allocation.
constexpr int kSlots = 64;
constexpr std::size_t kMessage = 600;
struct Slot {
  std::atomic<std::uintptr_t> begin{0}, end{0};
  char message[kMessage];
};
Slot slots[kSlots];
std::mutex slots_mutex;  // taking and giving back slots, not the handler
bool handler_installed = false;

void on_sigbus(int sig, siginfo_t* info, void*) {
  const auto at = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (auto& s : slots) {
    const std::uintptr_t b = s.begin.load(std::memory_order_acquire), e = s.end.load(std::memory_order_acquire);
    if (b != 0 && b <= at && at < e) {
      const ssize_t written = ::write(STDERR_FILENO, s.message, std::strlen(s.message));
      (void)written;
      ::_exit(1);
    }
  }
  // Not ours: the default action, as if no handler were installed.
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// Slot index, or -1 when all are taken.
int take_slot(const std::string& path) {
  std::lock_guard<std::mutex> lock(slots_mutex);
  if (!handler_installed) {
    struct sigaction sa {};
    sa.sa_sigaction = on_sigbus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    if (::sigaction(SIGBUS, &sa, nullptr) != 0) return -1;
    handler_installed = true;
  }
  for (int i = 0; i < kSlots; ++i)
    if (slots[i].end.load(std::memory_order_relaxed) == 0) {
      // Reserved (end != 0, begin still 0: the handler skips it) until set.
      slots[i].end.store(1, std::memory_order_relaxed);
      std::string m = "sdlc: error: '" + path.substr(0, kMessage - 120) +
                      "' was cut short by another program while sdlc read it; nothing was written [io-error]\n"
                      "1 error generated.\n";
      std::memcpy(slots[i].message, m.c_str(), m.size() + 1);
      return i;
    }
  return -1;
}

void give_slot(int i) {
  std::lock_guard<std::mutex> lock(slots_mutex);
  slots[i].begin.store(0, std::memory_order_release);
  slots[i].end.store(0, std::memory_order_release);
}

}  // namespace

std::unique_ptr<MappedText> MappedText::map(const std::string& path, std::size_t size,
                                            const std::function<bool(int fd)>& accept) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  if (size < kMinSize || page == 0 || size % page == 0) return nullptr;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || static_cast<std::size_t>(st.st_size) != size ||
      (accept && !accept(fd))) {
    ::close(fd);  // changed since stat(): read it instead
    return nullptr;
  }
  const int slot = take_slot(path);
  if (slot < 0) {
    ::close(fd);
    return nullptr;
  }
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);  // the mapping keeps the file
  if (p == MAP_FAILED) {
    give_slot(slot);
    return nullptr;
  }
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  slots[slot].end.store(begin + (size + page - 1) / page * page, std::memory_order_release);
  slots[slot].begin.store(begin, std::memory_order_release);
  return std::unique_ptr<MappedText>(new MappedText(static_cast<const char*>(p), size, slot));
}

MappedText::~MappedText() {
  ::munmap(const_cast<char*>(data_), size_);
  give_slot(slot_);
}

}  // namespace sdl
