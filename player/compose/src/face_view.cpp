#include "fala/compose/face_view.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace fala::compose {
namespace {

render::PixelRect clipped(double x0, double y0, double x1, double y1, int width, int height) {
  const int left = std::clamp(static_cast<int>(std::floor(std::min(x0, x1))), 0, width);
  const int right = std::clamp(static_cast<int>(std::ceil(std::max(x0, x1))), 0, width);
  const int top = std::clamp(static_cast<int>(std::floor(std::min(y0, y1))), 0, height);
  const int bottom = std::clamp(static_cast<int>(std::ceil(std::max(y0, y1))), 0, height);
  return {left, top, right - left, bottom - top};
}

}  // namespace

glm::dvec2 projectToImage(const render::Camera& camera, int width, int height, const glm::vec3& point) {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const glm::vec4 clip = camera.projection(aspect) * camera.view() * glm::vec4(point, 1.0f);
  const double ndcX = clip.x / clip.w, ndcY = clip.y / clip.w;
  // NDC y points up; image rows go down.
  return {(ndcX + 1.0) * 0.5 * width, (1.0 - ndcY) * 0.5 * height};
}

render::PixelRect mouthRegion(const render::Camera& camera, int width, int height,
                              const face::Landmarks& lm) {
  const glm::vec3 up(0.0f, lm.unitsPerMm, 0.0f);
  const glm::vec3 cornerL = lm.p2.position, cornerR = lm.p2Mirror.position;
  const glm::vec3 margin = 0.2f * (cornerL - cornerR);
  const glm::dvec2 a = projectToImage(camera, width, height, cornerL + margin);
  const glm::dvec2 b = projectToImage(camera, width, height, cornerR - margin);
  const glm::dvec2 top = projectToImage(camera, width, height, lm.p1.position + 6.0f * up);
  const glm::dvec2 bottom = projectToImage(camera, width, height, lm.p3.position - 16.0f * up);
  return clipped(a.x, top.y, b.x, bottom.y, width, height);
}

render::PixelRect faceRegion(const render::Camera& camera, int width, int height, const face::Landmarks& lm,
                             double faceHeights) {
  const glm::dvec2 nose = projectToImage(camera, width, height, lm.f1);
  const glm::dvec2 lip = projectToImage(camera, width, height, lm.p1.position);
  const glm::dvec2 chin = projectToImage(camera, width, height, lm.p4.position);
  const double h = faceHeights * std::abs(chin.y - nose.y), w = 0.75 * h;
  const glm::dvec2 c = 0.5 * (nose + lip);
  // The forehead is above the centre, more of it than the chin below.
  return clipped(c.x - w / 2, c.y - 0.6 * h, c.x + w / 2, c.y + 0.4 * h, width, height);
}

render::Image crop(const render::Image& image, const render::PixelRect& rect) {
  const render::PixelRect r =
      clipped(rect.x, rect.y, rect.x + rect.width, rect.y + rect.height, image.width, image.height);
  render::Image out;
  out.width = r.width;
  out.height = r.height;
  out.rgba.resize(static_cast<size_t>(r.width) * r.height * 4);
  for (int y = 0; y < r.height; ++y) {
    std::memcpy(out.rgba.data() + static_cast<size_t>(y) * r.width * 4, image.pixel(r.x, r.y + y),
                static_cast<size_t>(r.width) * 4);
  }
  return out;
}

}  // namespace fala::compose
