#include <cstdio>
#include <string>

#include "fala/core/error.h"

#include "gl.h"

namespace fala::render::detail {

void checkGl(std::string_view what) {
  GLenum first = glGetError();
  if (first == GL_NO_ERROR) return;
  // Later flags would report against the next check otherwise.
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", first);
  throw SystemError(std::string(what) + ": GL error " + code);
}

}  // namespace fala::render::detail
