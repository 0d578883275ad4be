#include "core/paths.hpp"

#include <filesystem>

namespace magnav {

namespace fs = std::filesystem;

std::string path_from_folder(const std::string& folder, const std::string& file) {
  if (file.empty() || fs::path(file).is_absolute()) return file;
  const fs::path to = fs::absolute(file).lexically_normal();
  const fs::path from = fs::absolute(folder.empty() ? "." : folder).lexically_normal();
  const fs::path rel = to.lexically_relative(from);
  return rel.empty() ? to.string() : rel.string();
}

std::string path_in_folder(const std::string& folder, const std::string& recorded) {
  if (recorded.empty() || fs::path(recorded).is_absolute()) return recorded;
  return (fs::path(folder.empty() ? "." : folder) / recorded).lexically_normal().string();
}

}  // namespace magnav
