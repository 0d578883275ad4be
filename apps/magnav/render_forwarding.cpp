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

bool needs_renderer(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view verb = argv[1];
  for (const RenderVerb& v : kVerbs) {
    if (verb == v.name) return true;
  }
  if (verb != "analyze") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--figures" || a == "--figure" || a == "--report" || a.rfind("--figure=", 0) == 0) return true;
  }
  return false;
}

int exec_renderer(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string renderer = (self.parent_path() / "magnav-render").string();
  if (!ec) ::execv(renderer.c_str(), argv);
  std::fprintf(stderr, "magnav: %s draws, and needs %s (built with MAGNAV_WITH_RENDER=ON): %s\n", argv[1], renderer.c_str(),
               ec ? ec.message().c_str() : std::strerror(errno));
  return 2;
}

void add_render_verb_listing(CLI::App& app) {
  for (const RenderVerb& v : kVerbs) {
    CLI::App* c = app.add_subcommand(v.name, v.description);
    c->allow_extras();
  }
}

}  // namespace magnav::cli
