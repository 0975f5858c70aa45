// The GL entry points: glvnd's libOpenGL exports the core-profile functions,
// which dispatch to whichever context (EGL or GLX) is current, so no loader is
// needed. Private to fala_render.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <string_view>

#include <GL/glcorearb.h>

namespace fala::render::detail {

/// Throws fala::SystemError "<what>: GL error 0x..." if glGetError reports one
/// (drains every pending error flag).
void checkGl(std::string_view what);

}  // namespace fala::render::detail
