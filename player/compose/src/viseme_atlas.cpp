#include "fala/compose/viseme_atlas.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/vec4.hpp>

#include "fala/compose/face_view.h"
#include "fala/core/error.h"
#include "fala/motion/tongue.h"

namespace fala::compose {
namespace {

// Mask colours: material m is drawn as the sRGB red value kMaskStep * (m + 1)
// with green and blue 0 over a pure blue backdrop; unlit (ambient 1, no key,
// fill or highlight), so that the 8-bit value identifies the material exactly.
constexpr int kMaskStep = 12;

/// IEC 61966-2-1 decoding of an 8-bit sRGB value to linear light.
float linearFromSrgb(int v) {
  const float c = static_cast<float>(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

MaskClass classOf(const std::string& material, const std::string& part) {
  auto has = [](const std::string& s, const char* what) { return s.find(what) != std::string::npos; };
  if (has(material, "tooth") || has(material, "teeth"))
    return has(part, "lower") ? MaskClass::LowerTooth : MaskClass::Tooth;
  if (has(material, "gum")) return MaskClass::Gum;
  if (has(material, "tongue")) return MaskClass::Tongue;
  if (has(material, "cavity") || has(material, "mouth")) return MaskClass::Cavity;
  if (has(material, "eye")) return MaskClass::Eye;
  if (has(material, "skin") || has(material, "face") || has(material, "head")) return MaskClass::Skin;
  return MaskClass::Other;
}

// The mask head: one flat material per (part, primitive), its class in `classes`.
Head maskHead(const Head& head, std::vector<MaskClass>& classes) {
  Head m = head;
  m.mesh.materials.clear();
  m.mesh.textures.clear();
  for (face::MeshPart& part : m.mesh.parts) {
    for (face::Primitive& prim : part.primitives) {
      const bool known = prim.material >= 0 && prim.material < static_cast<int>(head.mesh.materials.size());
      const std::string material =
          known ? head.mesh.materials[static_cast<size_t>(prim.material)].name : "skin";
      const int id = static_cast<int>(m.mesh.materials.size());
      if (kMaskStep * (id + 1) > 255)
        throw InputError({head.name, 0, "materials"}, "too many primitives for a material mask (at most 21)");
      face::Material flat;
      flat.name = "mask";
      flat.baseColor = {linearFromSrgb(kMaskStep * (id + 1)), 0.0f, 0.0f, 1.0f};
      flat.specular = 0.0f;
      m.mesh.materials.push_back(flat);
      classes.push_back(classOf(material, part.name));
      prim.material = id;
    }
    std::fill(part.colors.begin(), part.colors.end(), glm::vec4(1.0f));
  }
  return m;
}

render::Lighting maskLighting() {
  render::Lighting l;
  l.key.color = l.fill.color = glm::vec3(0.0f);
  l.skyAmbient = l.groundAmbient = glm::vec3(1.0f);
  l.background[0] = 0;
  l.background[1] = 0;
  l.background[2] = 255;
  return l;
}

render::PixelRect boundsOf(const std::vector<glm::dvec2>& pts, int width, int height) {
  double x0 = pts[0].x, x1 = x0, y0 = pts[0].y, y1 = y0;
  for (const glm::dvec2& p : pts) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const int l = std::clamp(static_cast<int>(std::floor(x0)), 0, width);
  const int r = std::clamp(static_cast<int>(std::ceil(x1)), 0, width);
  const int t = std::clamp(static_cast<int>(std::floor(y0)), 0, height);
  const int b = std::clamp(static_cast<int>(std::ceil(y1)), 0, height);
  return {l, t, r - l, b - t};
}

}  // namespace

const char* atlasViewName(AtlasView view) {
  return view == AtlasView::Front ? "front" : "three-quarter";
}

int AtlasShot::countOf(MaskClass c) const {
  return static_cast<int>(std::count(mask.begin(), mask.end(), c));
}

MouthMeasures measureMouth(const AtlasShot& shot) {
  MouthMeasures m;
  const int w = shot.crop.width, h = shot.crop.height;
  int left = w, right = -1, tallest = 0;
  for (int x = 0; x < w; ++x) {
    int top = h, bottom = -1;
    for (int y = 0; y < h; ++y) {
      const MaskClass c = shot.mask[static_cast<size_t>(y) * w + x];
      const bool tooth = c == MaskClass::Tooth || c == MaskClass::LowerTooth;
      m.toothPixels += tooth;
      m.upperToothPixels += c == MaskClass::Tooth;
      m.lowerToothPixels += c == MaskClass::LowerTooth;
      m.tonguePixels += c == MaskClass::Tongue;
      const bool opening = tooth || c == MaskClass::Gum || c == MaskClass::Tongue || c == MaskClass::Cavity;
      if (!opening) continue;
      ++m.openingPixels;
      top = std::min(top, y), bottom = std::max(bottom, y);
    }
    if (bottom < 0) continue;
    left = std::min(left, x), right = std::max(right, x);
    tallest = std::max(tallest, bottom - top + 1);
  }
  m.openingWidth_px = right >= left ? right - left + 1 : 0;
  m.openingHeight_px = tallest;
  return m;
}

visemes::Posture atlasPosture(const visemes::Viseme& viseme) {
  visemes::Posture p = viseme.target;
  p.tongue = motion::TongueTargets::builtin().forViseme(viseme.name);
  return p;
}

double differingShare(const render::Image& a, const render::Image& b, float threshold) {
  if (a.width != b.width || a.height != b.height)
    throw InputError({"", 0, "crop"}, "mouth crops of different sizes cannot be compared");
  const size_t n = static_cast<size_t>(a.width) * a.height;
  if (n == 0) return 0.0;
  size_t differ = 0;
  for (size_t i = 0; i < n; ++i) {
    differ += std::abs(render::luma(&a.rgba[i * 4]) - render::luma(&b.rgba[i * 4])) > threshold;
  }
  return static_cast<double>(differ) / static_cast<double>(n);
}

VisemeAtlas::VisemeAtlas(const Head& head, FrameSize size, face::RigOptions rig, int samples)
    : size_(size), shaded_(head, size, rig, samples), masked_(maskHead(head, classOfColour_), size, rig) {
  masked_.renderer().renderer().setLighting(maskLighting());
  front_ = shaded_.camera();
}

render::Camera VisemeAtlas::camera(AtlasView view) const {
  render::Camera c = front_;
  if (view == AtlasView::ThreeQuarter) {
    // Orbit about the mouth, not the face centre, so the crop stays centred.
    const face::Landmarks& lm = shaded_.head().landmarks;
    c.target = 0.5f * (lm.p1.position + lm.p3.position);
    c.yaw_rad = static_cast<float>(40.0 * std::numbers::pi / 180.0);
  }
  return c;
}

render::PixelRect VisemeAtlas::mouthRect(AtlasView view) const {
  const int w = size_.width, h = size_.height;
  const render::Camera cam = camera(view);
  const face::Landmarks& lm = shaded_.head().landmarks;
  if (view == AtlasView::Front) return mouthRegion(cam, w, h, lm);
  // Three-quarters: both corners, above the upper lip, below the lower lip
  // and the space protruded lips reach (12 mm forward of the stomion).
  const glm::vec3 up(0.0f, lm.unitsPerMm, 0.0f), fwd(0.0f, 0.0f, lm.unitsPerMm);
  const glm::vec3 sto = 0.5f * (lm.p1.position + lm.p3.position);
  std::vector<glm::dvec2> pts;
  for (const glm::vec3& p :
       {lm.p2.position, lm.p2Mirror.position, lm.p1.position + 8.0f * up, lm.p3.position - 16.0f * up,
        sto + 12.0f * fwd + 6.0f * up, sto + 12.0f * fwd - 12.0f * up}) {
    pts.push_back(projectToImage(cam, w, h, p));
  }
  render::PixelRect r = boundsOf(pts, w, h);
  const int margin = r.width / 10;
  return boundsOf({{r.x - margin, r.y}, {r.x + r.width + margin, r.y + r.height}}, w, h);
}

int VisemeAtlas::stomionRow(AtlasView view) const {
  const face::Landmarks& lm = shaded_.head().landmarks;
  const glm::vec3 sto = 0.5f * (lm.p1.position + lm.p3.position);
  const glm::dvec2 p = projectToImage(camera(view), size_.width, size_.height, sto);
  return static_cast<int>(std::lround(p.y)) - mouthRect(view).y;
}

double VisemeAtlas::midlineColumn(AtlasView view) const {
  const glm::dvec2 p =
      projectToImage(camera(view), size_.width, size_.height, shaded_.head().landmarks.p3.position);
  return p.x - mouthRect(view).x;
}

AtlasShot VisemeAtlas::shoot(const std::string& name, const visemes::Posture& posture, AtlasView view) {
  AtlasShot shot;
  shot.viseme = name;
  shot.view = view;
  const render::PixelRect rect = mouthRect(view);
  shaded_.setCamera(camera(view));
  masked_.setCamera(camera(view));
  shot.crop = crop(shaded_.renderPosture(posture), rect);
  const render::Image mask = crop(masked_.renderPosture(posture), rect);
  shot.mask.resize(static_cast<size_t>(mask.width) * mask.height, MaskClass::Background);
  for (size_t i = 0; i < shot.mask.size(); ++i) {
    const uint8_t* p = &mask.rgba[i * 4];
    if (p[2] > 128) continue;  // backdrop
    const int m = (p[0] + kMaskStep / 2) / kMaskStep - 1;
    shot.mask[i] =
        m >= 0 && m < static_cast<int>(classOfColour_.size()) ? classOfColour_[m] : MaskClass::Other;
  }
  return shot;
}

}  // namespace fala::compose
