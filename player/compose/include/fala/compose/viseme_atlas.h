// The viseme atlas (docs/viseme-atlas.md): the mouth at each viseme target of a
// model, seen from the front (the clip camera) and from three-quarters, with
// the measures the mouth's acceptance figures are stated in (issue "A mouth
// that shows the viseme"): pixel difference between mouth crops, the visible
// pixels of teeth and tongue, the orifice's height/width.
//
// Pixels: render::Image, row 0 at the top. Crops are taken with
// compose::mouthRegion of the clip camera, so that every shot of one view has
// the same rectangle (postures can be compared pixel for pixel).
#pragma once

#include <string>
#include <vector>

#include "fala/compose/talking_head.h"
#include "fala/render/camera.h"
#include "fala/render/image.h"
#include "fala/render/image_measures.h"
#include "fala/visemes/viseme.h"

namespace fala::compose {

enum class AtlasView {
  Front,         ///< the clip camera (Fig. 13 framing)
  ThreeQuarter,  ///< 40 degrees toward the speaker's left, where protrusion shows
};
const char* atlasViewName(AtlasView view);  ///< "front", "three-quarter"

/// What a pixel of a material mask shows (AtlasShot::mask).
enum class MaskClass : uint8_t { Background, Skin, Eye, Tooth, Gum, Tongue, Cavity, Other, LowerTooth };

struct AtlasShot {
  std::string viseme;
  AtlasView view = AtlasView::Front;
  render::Image crop;              ///< the shaded mouth crop
  std::vector<MaskClass> mask;     ///< per crop pixel, row-major: what it shows
  int countOf(MaskClass c) const;  ///< pixels of the mask showing c
};

/// The measures of one shot.
struct MouthMeasures {
  int toothPixels = 0;       ///< upper + lower incisors (any tooth) visible
  int upperToothPixels = 0;  ///< upper teeth (Tooth)
  int lowerToothPixels = 0;  ///< lower teeth (LowerTooth: a tooth material on a part named "lower…")
  int tonguePixels = 0;
  int openingPixels = 0;          ///< anything seen through the lips (teeth, gum, tongue, cavity)
  double openingWidth_px = 0.0;   ///< horizontal extent of the opening
  double openingHeight_px = 0.0;  ///< vertical extent at the opening's widest... its tallest column
  double heightOverWidth() const { return openingWidth_px > 0 ? openingHeight_px / openingWidth_px : 0.0; }
};
MouthMeasures measureMouth(const AtlasShot& shot);

/// The posture the atlas shows for a viseme: its target with its group's
/// tongue target (motion::TongueTargets::builtin()).
visemes::Posture atlasPosture(const visemes::Viseme& viseme);

/// Share (0..1) of pixels whose grey level (Rec. 709 luma) differs by more
/// than `threshold` between two crops of the same size; throws InputError
/// for crops of different sizes.
double differingShare(const render::Image& a, const render::Image& b, float threshold = 20.0f);

/// Renders atlas shots of one head: a shaded pass and a material-mask pass
/// (flat, unlit colours per part and material: what each pixel shows) of the
/// same posture through the same camera.
class VisemeAtlas {
 public:
  /// `samples`: MSAA of the shaded pass, 4 as the stimuli's talking-head
  /// clips (protocol key `msaa`): the atlas shows what a subject sees. The
  /// mask pass is never multisampled (each pixel one class).
  VisemeAtlas(const Head& head, FrameSize size, face::RigOptions rig = {}, int samples = 4);
  AtlasShot shoot(const std::string& name, const visemes::Posture& posture, AtlasView view);
  /// The crop rectangle of a view (the same for every posture).
  render::PixelRect mouthRect(AtlasView view) const;
  /// The stomion's row inside the crop of `view`.
  int stomionRow(AtlasView view) const;
  /// Where the head's midline (x = 0 through the lower-lip point P3) falls in
  /// the crop of `view`, in pixels from the crop's left edge (sub-pixel).
  double midlineColumn(AtlasView view) const;
  render::Camera camera(AtlasView view) const;

 private:
  FrameSize size_;
  std::vector<MaskClass> classOfColour_;  // index: mask material (declared before masked_, which fills it)
  TalkingHead shaded_;
  TalkingHead masked_;
  render::Camera front_;  // the clip camera
};

}  // namespace fala::compose
