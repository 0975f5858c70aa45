// Where the face lands in a rendered frame: landmarks projected through the
// camera into pixels, the rectangles around the mouth and the face that the
// image measures and the README crops use, and an image crop.
//
// Pixels: x to the right, y down, (0, 0) the top-left corner of the top-left
// pixel (render::Image's row 0 is the top). Points are in the head frame and
// the head's own units (DESIGN.md), as the camera sees them.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "fala/face/landmarks.h"
#include "fala/render/camera.h"
#include "fala/render/image.h"
#include "fala/render/image_measures.h"

namespace fala::compose {

/// A head-frame point projected into a width × height frame, in pixels.
glm::dvec2 projectToImage(const render::Camera& camera, int width, int height, const glm::vec3& point);

/// A rectangle around the mouth at rest, wide and tall enough to hold it in any
/// posture of the viseme models: from 20 % of the mouth width outside each
/// corner, from 6 mm above P1 down to 16 mm below P3 (the [a] jaw opening of
/// the cdv model drops P3 by 11.5 mm), clipped to the image.
render::PixelRect mouthRegion(const render::Camera& camera, int width, int height,
                              const face::Landmarks& landmarks);

/// A rectangle around the face for illustrations: centred on the mouth–nose
/// region, `faceHeights` times the F1–P4 height tall (3 is hairline to chin),
/// 4:3 high:wide, clipped to the image.
render::PixelRect faceRegion(const render::Camera& camera, int width, int height,
                             const face::Landmarks& landmarks, double faceHeights = 3.6);

/// The pixels of `image` inside `rect` (clipped) as a new image.
render::Image crop(const render::Image& image, const render::PixelRect& rect);

}  // namespace fala::compose
