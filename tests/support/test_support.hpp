// Helpers shared by the test files: paths into the source tree and temporary files.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

namespace magnav::test {

inline std::string source_path(const std::string& rel) { return std::string(MAGNAV_SOURCE_DIR) + "/" + rel; }

// A fresh folder under the system temp dir, removed when the object goes.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "magnav-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// The paper robot's steering kp as its file declares it: tests that check the file reaches
// the firmware read the value rather than copy it, so a recalibration does not break them.
inline double robot_file_kp() {
  const auto j = nlohmann::json::parse(slurp(source_path("scenarios/robots/paper-robot.json")));
  return j.at("firmware").at("steering").at("kp_mm_s_per_mm").get<double>();
}

}  // namespace magnav::test
