#include "core/file_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "core/error.hpp"

namespace magnav {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int err) {
  throw InputError(path.string() + ": cannot " + what + ": " + std::strerror(err));
}

}  // namespace

std::string read_file_to_string(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "open", errno);
  // Sized once from the file's length and read straight into place: no regrowth and its
  // copies (a pipe has no length: it grows as it is read).
  struct stat st {};
  std::string data;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) data.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  for (;;) {
    if (got == data.size()) data.resize(std::max<std::size_t>(got + (1 << 16), got / 2 * 3));
    const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail(path, "read", err);
    }
    got += static_cast<std::size_t>(n);
    if (n == 0 || (S_ISREG(st.st_mode) && got == static_cast<std::size_t>(st.st_size))) break;
  }
  ::close(fd);
  data.resize(got);
  return data;
}

FileBytes::FileBytes(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    // The page cache's own pages, not copied into a buffer that would first have to be
    // zeroed. Not populated here: the readers touch every page at once on two threads
    // (the telemetry reader's newline count), which maps them faster than one call here
    // with MAP_POPULATE (measured in bench/README.md's history).
    const std::size_t size = static_cast<std::size_t>(st.st_size);
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) {
      map_ = p;
      size_ = size;
    }
  }
  if (fd >= 0) ::close(fd);
  // Not a regular file (a pipe), empty, or not mappable: the ordinary read, which also
  // reports why a file cannot be opened.
  if (!map_) copy_ = read_file_to_string(path);
}

void FileBytes::release(std::string_view part) const {
  if (!map_ || part.empty()) return;
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto lo = (reinterpret_cast<std::uintptr_t>(part.data()) + page - 1) / page * page;
  const auto hi = (reinterpret_cast<std::uintptr_t>(part.data()) + part.size()) / page * page;
  const auto base = reinterpret_cast<std::uintptr_t>(map_);
  if (lo < base || hi > base + size_ || hi <= lo) return;
  ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace magnav
