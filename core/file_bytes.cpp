#include "core/file_bytes.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/huge_pages.hpp"

namespace magnav {

FileBytes::FileBytes(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    // One anonymous buffer of the file's size, on huge pages where the kernel gives them,
    // filled by read(): mapping the file itself costs a page-table entry (and, on a virtual
    // machine, a trap) per 4 KiB, which for a 100 MB log is more than the copy.
    const std::size_t size = static_cast<std::size_t>(st.st_size);
    void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      advise_huge_pages(p, size);
      std::size_t got = 0;
      while (got < size) {
        const ssize_t n = ::read(fd, static_cast<char*>(p) + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
      }
      if (got == size) {
        map_ = p;
        size_ = size;
      } else {
        ::munmap(p, size);
      }
    }
  }
  if (fd >= 0) ::close(fd);
  // Not a regular file (a pipe), empty, or short: the ordinary read, which also reports why
  // a file cannot be opened.
  if (!map_) copy_ = read_file_to_string(path);
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace magnav
