#include "core/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.hpp"

namespace magnav {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int err) {
  throw InputError(path.string() + ": cannot " + what + ": " + std::strerror(err));
}

void write_all(int fd, std::string_view bytes, const std::filesystem::path& path, const std::string& tmp) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(path, "write", err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) fail(path, "create its folder", ec.value());
  }
  // A unique name per process and call, so that parallel writers never share a temp file.
  tmp_ = path.string() + ".tmp.XXXXXX";
  fd_ = ::mkstemp(tmp_.data());
  if (fd_ < 0) fail(path, "create a temporary file", errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::append(std::string_view bytes) {
  const int fd = fd_;
  fd_ = -1;  // a failed write closes and removes the temporary itself
  write_all(fd, bytes, path_, tmp_);
  fd_ = fd;
}

void AtomicFileWriter::commit() {
  // mkstemp creates 0600; outputs are ordinary files.
  ::fchmod(fd_, 0644);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, "write", err);
  }
  // A file already there is exchanged with the new one, then removed under the temporary
  // name: for a reader the same atomic swap as rename(2), but ext4 takes a rename over an
  // existing file as its cue to flush the new file's data at once (auto_da_alloc), which
  // cost a re-run into the same folder 40-80 ms for a 44 MB deviation.csv here; after an
  // exchange the data is written back on the kernel's usual schedule, as for a new file.
  // (Like every output here, unsynced: atomic for readers and for a process that dies, not
  // promised through a power cut; ext4's flush only narrowed that window for replacements.)
  // Anything else (no file there, a folder, a filesystem without exchange): rename(2).
  struct stat there {};
  if (::lstat(path_.c_str(), &there) == 0 && S_ISREG(there.st_mode) &&
      ::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0) {
    ::unlink(tmp_.c_str());  // the old file, now under the temporary name
    return;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, "rename into place", err);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  AtomicFileWriter out(path);
  out.append(contents);
  out.commit();
}

}  // namespace magnav
