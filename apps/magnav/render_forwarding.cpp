#include "apps/magnav/render_forwarding.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

namespace magnav::cli {

namespace {

const RenderVerb kVerbs[] = {
    {"figures", "Simulate the paper's runs; write its figures, Table I and videos"},
    {"video", "Render a run to a video: a folder from simulate, or a robot's log with --track"},
    {"studies", "Studies beyond the paper: light, air gap, speed, scheduling, auto-tuned and adaptive steering"},
    {"validate", "Table I as a prediction: priors sampled, each cell's band against the paper"},
};

}  // namespace

const DrawingFlag kAnalyzeDrawingFlags[3] = {
    {"--figures", "with --out: every figure the logs allow (error-vs-distance, overlay, pitch), PNG + SVG", false},
    {"--report", "with --out: also OUT/report.html, one self-contained page of the runs (implies --figures)", false},
    {"--figure", "with --out: this figure, required of every log (repeat): error-vs-distance, overlay, pitch", true},
};

const RenderVerb* render_verbs(int* count) {
  *count = static_cast<int>(sizeof kVerbs / sizeof kVerbs[0]);
  return kVerbs;
}

const char* render_verb_description(const char* name) {
  for (const RenderVerb& v : kVerbs) {
    if (std::string_view(v.name) == name) return v.description;
  }
  return "";
}

namespace {

std::filesystem::path renderer_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : self.parent_path() / "magnav-render";
}

// A report argument that is a run's folder without its figures, or a folder of such runs.
bool lacks_figures(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (fs::exists(dir / "metrics.json", ec)) return !fs::exists(dir / "error-vs-distance.svg", ec);
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory(ec) && fs::exists(e.path() / "metrics.json", ec) &&
        !fs::exists(e.path() / "error-vs-distance.svg", ec)) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool needs_renderer(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view verb = argv[1];
  for (const RenderVerb& v : kVerbs) {
    if (verb == v.name) return true;
  }
  if (verb == "report") {
    std::error_code ec;
    if (!std::filesystem::exists(renderer_path(), ec)) return false;
    for (int i = 2; i < argc; ++i) {
      if (argv[i][0] != '-' && lacks_figures(argv[i])) return true;
    }
    return false;
  }
  if (verb != "analyze") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    for (const DrawingFlag& f : kAnalyzeDrawingFlags) {
      if (a == f.flag || (f.takes_value && a.rfind(std::string(f.flag) + "=", 0) == 0)) return true;
    }
  }
  return false;
}

int exec_renderer(char** argv) {
  const std::filesystem::path path = renderer_path();
  const std::string renderer = path.empty() ? std::string("magnav-render") : path.string();
  if (!path.empty()) ::execv(renderer.c_str(), argv);
  std::fprintf(stderr, "magnav: %s draws, and needs %s (built with MAGNAV_WITH_RENDER=ON): %s\n", argv[1],
               renderer.c_str(), path.empty() ? "cannot find this program's folder" : std::strerror(errno));
  return 2;
}

void add_render_verb_listing(CLI::App& app) {
  for (const RenderVerb& v : kVerbs) {
    CLI::App* c = app.add_subcommand(v.name, v.description);
    c->allow_extras();
  }
}

}  // namespace magnav::cli
