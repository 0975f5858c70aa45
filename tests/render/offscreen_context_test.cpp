// The EGL surfaceless context and the FBO: they must work with no display and no GPU.
#include <iostream>
#include <memory>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/render/egl_context.h"
#include "fala/render/framebuffer.h"
#include "fala/render/offscreen_renderer.h"

namespace fala::render {
namespace {

TEST(OffscreenContext, IsOpenGl33CoreWithoutDisplay) {
  EglContext context;
  const GlInfo info = currentGlInfo();
  std::cout << "EGL platform: " << context.platform()
            << (context.surfaceless() ? " (no surface)" : " (pbuffer)") << "\nGL: " << info.version << " | "
            << info.renderer << " | GLSL " << info.glsl << "\n";
  EXPECT_GE(info.major * 10 + info.minor, 33);
  EXPECT_TRUE(info.core);
  EXPECT_FALSE(context.platform().empty());
}

TEST(OffscreenContext, SeveralContextsLiveAndDieIndependently) {
  // eglTerminate is not reference-counted by EGL; destroying the first context
  // must not break the second.
  auto first = std::make_unique<EglContext>();
  EglContext second;
  first.reset();
  second.makeCurrent();
  EXPECT_GE(currentGlInfo().major, 3);
}

TEST(OffscreenContext, FramebufferClampsSamplesAndReadsItsSize) {
  EglContext context;
  Framebuffer fb(8, 4, 64);  // no implementation offers 64 samples: clamped to GL_MAX_SAMPLES
  EXPECT_GT(fb.samples(), 1);
  EXPECT_LT(fb.samples(), 64);
  fb.bind();
  std::vector<uint8_t> rgba;
  fb.readPixels(rgba);
  EXPECT_EQ(rgba.size(), 8u * 4u * 4u);
}

TEST(OffscreenContext, RejectsImpossibleSizes) {
  OffscreenOptions options;
  options.width = 0;
  EXPECT_THROW(OffscreenRenderer{options}, InputError);
  options.width = 100000;
  EXPECT_THROW(OffscreenRenderer{options}, InputError);
}

}  // namespace
}  // namespace fala::render
