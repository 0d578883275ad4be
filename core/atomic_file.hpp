// Writing outputs so that a reader never sees a half-written file: the bytes go to a
// temporary file beside the target, which is renamed over it only once complete.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace magnav {

// Writes `contents` to `path` atomically; creates missing parent folders.
// Throws InputError (naming the path) when the folder cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// The same for contents written in pieces (a big CSV without building it whole): append,
// then commit() renames it into place; destroyed uncommitted, the temporary is removed.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::filesystem::path& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void append(std::string_view bytes);
  void commit();

 private:
  std::filesystem::path path_;
  std::string tmp_;
  int fd_ = -1;
};

}  // namespace magnav
