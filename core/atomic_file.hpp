// Writing outputs so that a reader never sees a half-written file: the bytes go to a
// temporary file beside the target, which is renamed over it only once complete.
#pragma once

#include <filesystem>
#include <string_view>

namespace magnav {

// Writes `contents` to `path` atomically; creates missing parent folders.
// Throws InputError (naming the path) when the folder cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file. Throws InputError naming the path when it cannot be read.
std::string read_file_to_string(const std::filesystem::path& path);

}  // namespace magnav
