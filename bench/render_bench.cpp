// Offscreen rendering speed at 640x480 (issue 3 "Figures"): a ~20k-triangle
// head-sized sphere whose vertices move every frame (one glBufferSubData per
// frame) drawn and read back, against a same-run baseline of clear + readback
// frames (what any frame costs with nothing drawn). Prints fps, x real time at
// 30 fps, and the ratio to the baseline. Render + encode must reach 3x real time
// at 30 fps, so rendering alone needs well above 90 fps (the goal set is ~150).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "fala/face/mesh.h"
#include "fala/render/egl_context.h"
#include "fala/render/offscreen_renderer.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kVideoFps = 30.0;
constexpr float kPi = 3.14159265f;

// A head-sized UV sphere (radius 90 mm) with rings*segments*2 triangles.
fala::face::HeadMesh denseSphere(int rings, int segments) {
  fala::face::HeadMesh mesh;
  fala::face::Material skin;
  skin.baseColor = glm::vec4(0.75f, 0.52f, 0.42f, 1.0f);
  mesh.materials.push_back(skin);
  fala::face::MeshPart part;
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * s / segments;
      const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      part.positions.push_back(90.0f * n);
      part.normals.push_back(n);
    }
  }
  fala::face::Primitive prim;
  const auto stride = static_cast<uint32_t>(segments + 1);
  for (uint32_t r = 0; r < static_cast<uint32_t>(rings); ++r)
    for (uint32_t s = 0; s < static_cast<uint32_t>(segments); ++s) {
      const uint32_t a = r * stride + s, b = a + stride;
      prim.indices.insert(prim.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  part.primitives.push_back(std::move(prim));
  mesh.parts.push_back(std::move(part));
  return mesh;
}

// Moves the lower half like an opening jaw: frame k of a 30 fps clip.
void deform(const fala::face::HeadMesh& rest, fala::face::HeadMesh& out, int k) {
  const float open_mm = 10.0f * (0.5f + 0.5f * std::sin(2.0f * kPi * static_cast<float>(k) / 15.0f));
  const auto& src = rest.parts[0].positions;
  auto& dst = out.parts[0].positions;
  for (size_t i = 0; i < src.size(); ++i) {
    dst[i] = src[i];
    if (src[i].y < 0.0f) dst[i].y -= open_mm * (-src[i].y / 90.0f);
  }
}

// Frames per second of `frame` over at least `minSeconds`.
double measure(const std::function<void(int)>& frame, double minSeconds = 2.0) {
  for (int k = 0; k < 5; ++k) frame(k);  // warm-up (shader JIT, first uploads)
  int frames = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (elapsed < minSeconds) {
    frame(frames++);
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return frames / elapsed;
}

void report(const char* label, double fps, double baselineFps) {
  std::printf("%-44s %8.1f fps  %6.2fx real time at 30 fps  %5.3f of baseline\n", label, fps, fps / kVideoFps,
              fps / baselineFps);
}

// The 1-minute load average: on a shared 2-core machine the absolute fps
// depend on it; the ratios to the same-run baseline much less.
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "unknown" : one;
}

double movingFps(fala::render::OffscreenRenderer& r, const fala::render::Camera& cam,
                 const fala::face::HeadMesh& rest, fala::face::HeadMesh& moving, fala::render::Image& img) {
  r.setMesh(rest);
  return measure([&](int k) {
    deform(rest, moving, k);
    r.updateMesh(moving);
    r.render(cam, img);
  });
}

}  // namespace

int main() {
  using namespace fala::render;
  const fala::face::HeadMesh rest = denseSphere(100, 100);
  fala::face::HeadMesh moving = rest;
  const size_t triangles = rest.parts[0].primitives[0].indices.size() / 3;

  // Full redraws (incremental off) for the rows below, as before incremental
  // redraw existed; the moving-mesh row is repeated with it on at the end.
  OffscreenOptions full;
  full.incremental = false;
  OffscreenRenderer r(full);  // 640x480, no MSAA
  const GlInfo info = currentGlInfo();
  std::printf("GL %s | %s | EGL platform %s\n", info.version.c_str(), info.renderer.c_str(),
              r.context().platform().c_str());
  std::printf("mesh: %zu triangles, %zu vertices; frame %dx%d; load average %s\n\n", triangles,
              rest.parts[0].positions.size(), r.width(), r.height(), loadAverage().c_str());
  const Camera cam = frameBox(meshBounds(rest), r.aspect(), 0.8f);
  Image img;

  // Baseline: the same renderer with nothing uploaded: clear + readback.
  const double baseline = measure([&](int) { r.render(cam, img); });
  report("baseline: clear + readback", baseline, baseline);

  r.setMesh(rest);
  const double staticFps = measure([&](int) { r.render(cam, img); });
  report("static mesh: draw + readback", staticFps, baseline);

  const double moving1 = movingFps(r, cam, rest, moving, img);
  report("moving mesh: deform + upload + draw + readback", moving1, baseline);

  OffscreenOptions culling = full;
  culling.cullBackFaces = true;
  OffscreenRenderer rc(culling);
  const double movingCulled = movingFps(rc, cam, rest, moving, img);
  report("moving mesh, back faces culled", movingCulled, baseline);

  OffscreenOptions msaa = full;
  msaa.samples = 4;
  OffscreenRenderer r4(msaa);
  const double movingMsaa = movingFps(r4, cam, rest, moving, img);
  report("moving mesh, MSAA 4x", movingMsaa, baseline);

  OffscreenRenderer ri;  // the default: incremental redraw (the lower half moves: about half the sphere)
  const double movingIncremental = movingFps(ri, cam, rest, moving, img);
  report("moving mesh, incremental redraw", movingIncremental, baseline);
  std::printf("MSAA 4x / samples 1 (moving mesh, frame time): %.2f\n", moving1 / movingMsaa);
  std::printf("incremental / full redraw (moving mesh, frame time): %.2f\n", moving1 / movingIncremental);
  std::printf(
      "\nrendering alone at 640x480 (full redraws): %.2fx real time at 30 fps; "
      "render+encode needs 3x; load average now %s\n",
      moving1 / kVideoFps, loadAverage().c_str());
  return 0;
}
