// One `magnav`, two executables: `magnav` links no renderer (OpenCV, GL and FreeType pull
// in some 200 shared libraries and a quarter of a second of start-up), and hands the verbs
// that draw to `magnav-render`, built beside it, by exec with the same arguments. The
// render-free program still lists those verbs in its --help.
#pragma once

#include <CLI/CLI.hpp>

namespace magnav::cli {

struct RenderVerb {
  const char* name;
  const char* description;
};

// figures, video, studies, validate: what magnav-render runs.
const RenderVerb* render_verbs(int* count);
const char* render_verb_description(const char* name);

// analyze's options that make it draw, declared once: cmd_analyze registers them, and
// needs_renderer hands an analyze that gives one to magnav-render.
struct DrawingFlag {
  const char* flag;
  const char* help;
  bool takes_value;  // --figure NAME (also --figure=NAME)
};
extern const DrawingFlag kAnalyzeDrawingFlags[3];

// Whether these arguments ask for a verb that draws (one of the render verbs, analyze with
// --figures or --figure, or a report of a run folder that lacks its figures, which are
// drawn from its log) and the renderer is there to draw (a report without it shows notes).
bool needs_renderer(int argc, char** argv);

// Replaces this process with magnav-render from this program's folder, the same
// arguments. Returns only on failure, with the exit code (2) after a one-line error.
int exec_renderer(char** argv);

// The render verbs in this program's --help: each forwards before parsing, so these are
// never run here.
void add_render_verb_listing(CLI::App& app);

}  // namespace magnav::cli
