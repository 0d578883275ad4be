#include "core/file_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/atomic_file.hpp"

namespace magnav {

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

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace magnav
