#include "render/gl_api.hpp"

namespace magnav::render {

const char* GlApi::load(void* (*get_proc)(const char*)) {
#define MAGNAV_GL_LOAD(type, name)                     \
  name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (name == nullptr) return "gl" #name;
  MAGNAV_GL_FUNCTIONS(MAGNAV_GL_LOAD)
#undef MAGNAV_GL_LOAD
  return nullptr;
}

}  // namespace magnav::render
