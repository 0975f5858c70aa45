// Lip rounding with a shape (docs/face.md, "Rounding"): an extension of §V's
// lip regions. Eq. 5–8 interpolate each lip between its middle point and the
// corners, so the opening between the lips is always a lens whose height falls
// off like a raised cosine from the middle to the corners; drawing the corners
// in only shortens the lens, and [u] stays a slit (4 × 38 mm in the default
// head). In a rounded vowel the lateral parts of the lips close and the
// opening is a small, round orifice in the middle (Abry & Boë 1986,
// "Laws for lips", Speech Communication 5: inner-lip width of French [u] and
// [y] about 1 cm against a lip aperture of a few millimetres).
//
// The rounding index ρ (0 spread or neutral, 1 full [u] rounding) is read from
// the posture itself: the corners drawn in (−P2x) and the lips protruded
// (mean of P1z and P3z). At ρ the opening's height at lateral position x is
//   g(x) = (1 − ρ)·g_paper(x) + ρ·g_mid·max(0, 1 − (x'/x_o)²)^1.5,
// g_paper the lens of eq. 6, g_mid the aperture at the middle (P1 − P3, kept
// exact), x' the position scaled with the corners' displacement and x_o the
// orifice half-width. The lips' free edges (and the inner lip behind them) move
// each by half the change; the correction fades over the vermilion, so the skin
// beyond it follows eq. 6 unchanged. The fiducials are untouched: at x = 0 the
// two profiles agree and at the corners both are 0.
//
// The same step keeps the edges honest for every posture: they never pass
// through each other and open no more than the middle aperture (so lips that
// touch at the middle touch all along), and under compression the inner lips,
// which roll back into the mouth, are pressed flat onto the contact plane: no
// dark wedge of mouth shows through the seam.
//
// Units: millimetres; lateral positions from the corners' midpoint along the
// corners' line.
#pragma once

#include "fala/visemes/viseme.h"

namespace fala::face {

struct LipShapeOptions {
  /// Corners drawn in (−P2x, mm) for full rounding: the cdv [u] target's 6 mm.
  double fullRoundingCornersIn_mm = 6.0;
  /// Mean protrusion of P1 and P3 (mm) for full rounding: the cdv [u] target's 4.5 mm.
  double fullRoundingProtrusion_mm = 4.5;
  /// Corner and protrusion displacement (mm) below which a posture is not
  /// rounded at all: neutral and spread targets move the corners by up to 1 mm.
  double roundingOnset_mm = 1.0;
  /// Orifice half-width at full rounding (Abry & Boë 1986: about 1 cm wide).
  double orificeHalfWidth_mm = 5.5;
  /// Vertical band around the free edges (from the corners' line, at rest)
  /// that takes the whole correction, and where it has faded out: the
  /// vermilion (7.6 mm high upper lip, 9.5 mm lower in the default head).
  double edgeBandFull_mm = 2.0;
  double edgeBandEnd_mm = 8.0;
  /// Compression (how far the lips aim beyond contact, lip_contact.h) at which
  /// the inner lips are pressed fully flat onto the contact plane: the 1.5 mm
  /// of the bilabial targets (Löfqvist & Gracco 1997).
  double fullFlatteningCompression_mm = 1.5;
  /// Labiodental tuck: lower-lip retraction (−P3z, mm) from which it starts
  /// and at which it is full (cdv f1 retracts 3.4 mm, f2 1.9 mm), and the
  /// lower lip's rise over the chin (P3y − P4y, mm) likewise (f1 and f2: 3 mm;
  /// every other target 2 mm or less).
  double tuckRetractionOnset_mm = 0.5, tuckRetractionFull_mm = 1.9;
  double tuckRiseOnset_mm = 2.0, tuckRiseFull_mm = 3.0;
  /// Where the tucked lower lip's edge goes: this far below the incisal edge,
  /// and rolled back this far; across the incisors (half-width), fading out
  /// toward the corners over tuckFade_mm.
  double tuckBelowEdge_mm = 0.4, tuckRollBack_mm = 2.0;
  double tuckHalfWidth_mm = 9.0, tuckFade_mm = 8.0;
  /// Eversion: a lip protruded beyond evertOnset_mm (its own voluntary
  /// forward displacement, P1z for the upper lip, P3z less the jaw's share for
  /// the lower) rolls outward: its free edge turns out by evertGain times the
  /// excess (upper up, lower down, and half that forward) while the inner lip
  /// behind it stays, so the moist inner lip shows as a darker band round the
  /// orifice. Only where the lips are apart: scaled by the edge gap over
  /// evertFullGap_mm. A visual model, not a measured one (no kinematic data
  /// on eversion were found); 0 gain turns it off.
  double evertOnset_mm = 1.5, evertGain = 0.4, evertFullGap_mm = 1.5;
};

/// Labiodental tuck τ in [0, 1] ([f v]): the lower lip retracted (−P3z) and
/// raised over the jaw (P3y − P4y), both counted from onsets (lip_shape.h
/// options); the lower lip's edge then goes under the upper incisors' edge.
double labiodentalTuck(const visemes::Posture& posture, const LipShapeOptions& options = {});

/// ρ in [0, 1]: the mean of the corners' inward share and the protrusion's
/// share, each counted from roundingOnset_mm.
double roundingIndex(const visemes::Posture& posture, const LipShapeOptions& options = {});

/// The opening height at a lateral position, both profiles as above.
/// `x_mm` at rest, `halfWidthRest_mm` the rest half mouth width a,
/// `cornersIn_mm` how far the corners moved in (−P2x), `gapPaper_mm` the eq. 6
/// height there, `gapMid_mm` the middle aperture.
double roundedGap_mm(double x_mm, double halfWidthRest_mm, double cornersIn_mm, double gapPaper_mm,
                     double gapMid_mm, double rho, const LipShapeOptions& options = {});

/// Eversion of one lip (mm the free edge turns out) for its voluntary
/// protrusion `protrusion_mm`, before the gap scaling (options above).
double lipEversion_mm(double protrusion_mm, const LipShapeOptions& options = {});

/// Share (0..1) of the correction a vertex at height `y_mm` over the corners'
/// line (at rest) takes: 1 within edgeBandFull_mm, smoothstep to 0 at edgeBandEnd_mm.
double lipEdgeWeight(double y_mm, const LipShapeOptions& options = {});

}  // namespace fala::face
