// A file's bytes as a read-only view, for the readers of big logs: a regular file is mapped
// (no copy, no zero-filling, no regrowth), anything else (a pipe, /dev/stdin) is read into
// memory as it comes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace magnav {

// Reads a whole file. Throws InputError "PATH: cannot open: why" (or read).
std::string read_file_to_string(const std::filesystem::path& path);

class FileBytes {
 public:
  // Throws InputError "PATH: cannot open: why".
  explicit FileBytes(const std::filesystem::path& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  // Lets the pages wholly inside `part` (of view()) go from this process's memory, for a
  // reader done with them: a mapped file's pages stay in the page cache and come back if
  // touched again; a copy is kept as it is.
  void release(std::string_view part) const;

  std::string_view view() const {
    return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(copy_);
  }

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string copy_;
};

}  // namespace magnav
