// The same inputs give byte-identical frames: in one renderer, across two
// renderers in one process, and across processes (the test binary re-runs
// itself and compares the SHA-256 of a frame).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/files.h"
#include "fala/render/offscreen_renderer.h"

#include "test_meshes.h"

namespace fala::render {
namespace {

std::string frameHash() {
  OffscreenRenderer r;
  face::HeadMesh mesh = test::sphereMesh(glm::vec3(0.0f), 1.0f, 64, 96);
  mesh.parts.push_back(test::box({-0.3f, -0.3f, 0.8f}, {0.3f, 0.3f, 1.2f}, 0));
  r.setMesh(mesh);
  Camera cam = frameBox(meshBounds(mesh), r.aspect());
  cam.orbit(0.3f, 0.1f);
  const Image img = r.render(cam);
  return sha256Hex(std::string_view(reinterpret_cast<const char*>(img.rgba.data()), img.rgba.size()));
}

TEST(Determinism, RepeatedFramesAreByteIdentical) {
  OffscreenRenderer r;
  const face::HeadMesh mesh = test::sphereMesh();
  r.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), r.aspect());
  const Image a = r.render(cam);
  const Image b = r.render(cam);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(Determinism, TwoRenderersGiveTheSameBytes) {
  OffscreenRenderer r1, r2;
  const face::HeadMesh mesh = test::sphereMesh();
  r1.setMesh(mesh);
  r2.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), r1.aspect());
  const Image a = r1.render(cam);
  const Image b = r2.render(cam);
  const Image a2 = r1.render(cam);  // interleaved use of the two contexts
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, a2.rgba);
}

// Helper run by AcrossProcesses in a child process; skipped otherwise.
TEST(Determinism, PrintFrameHashForParent) {
  if (std::getenv("FALA_RENDER_PRINT_HASH") == nullptr) GTEST_SKIP() << "runs only as AcrossProcesses' child";
  std::printf("frame-hash=%s\n", frameHash().c_str());
}

std::string childHash() {
  // popen runs a shell, whose /proc/self is the shell: resolve our own binary first.
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "";
  std::string command = "FALA_RENDER_PRINT_HASH=1 '" + std::string(self, n) +
                        "' --gtest_filter=Determinism.PrintFrameHashForParent 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  pclose(pipe);
  const size_t at = out.find("frame-hash=");
  return at == std::string::npos ? out : out.substr(at + 11, 64);
}

TEST(Determinism, AcrossProcesses) {
  const std::string here = frameHash();
  const std::string first = childHash();
  const std::string second = childHash();
  EXPECT_EQ(first, here);
  EXPECT_EQ(second, here);
}

}  // namespace
}  // namespace fala::render
