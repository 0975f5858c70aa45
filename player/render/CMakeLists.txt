# OpenGL 3.3 core rendering: EGL surfaceless offscreen, GLFW windows.
fala_library(fala_render DEPS fala_face PRIVATE_DEPS PkgConfig::EGL PkgConfig::OPENGL glfw OpenImageIO::OpenImageIO)
