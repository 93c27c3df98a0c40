#pragma once
// Camera response from an exposure bracket, the thesis's method: align the frames with
// median threshold bitmaps (Ward 2003, "Fast, robust image registration for compositing
// high dynamic range photographs from hand-held exposures"; OpenCV's AlignMTB), then
// recover the inverse response with Debevec and Malik 1997 ("Recovering high dynamic
// range radiance maps from photographs"; OpenCV's CalibrateDebevec). The result can be
// the prior of the self-calibration (radiometry.h), where it fixes what overlapping
// images of unknown exposure cannot: the scale gamma and each channel's offset.
//
// Normalisation: Debevec's g(Z) = log E + log t is pinned by OpenCV at g(128) = 0 in each
// channel, an arbitrary per-channel scale of f^-1 (E absorbs any constant: the scale is
// not observable from the bracket's ratios). We want f_c^-1(255) = 1 (every channel clips
// at linear 1, radiometry.h), but Debevec's curve at the top codes rests on a few
// low-weight samples, the smoothness term and the clipped pixels (OpenCV's hat weight of
// code 255 is 1, not 0): measured, log D at code 254 was 0.4 too high. Two ways, in order:
// - from clipping, when the bracket clips enough pixels: the level in D's units at which
//   pixels turn to 255, predicted from their other frames, is where codes round to 255
//   (details in the .cpp): f^-1(254.5/255), which for curves that end steeply is below 1
//   (an S-curve with a = 1.6: by 0.044 in log). The last half code comes from the top
//   of the curve measured the same way (where codes turn to 240, 245, 250, 253) and a
//   power-law end log D = L - A (255 - code)^q through those points (the .cpp). Measured
//   on the eval's first views with seven exposures: f^-1 within 0.003..0.031 log RMSE
//   per channel where taking the 254.5 level as linear 1 was off by up to 0.07;
// - else the brief's: the model with a free offset b_c,
//     log D_c(code) = b_c + log(y) sum_k a_{c,k} y^k,   y = code / 255,
//   fitted over the codes where the hat weights are reliable (fitLowCode..fitHighCode,
//   default 10..245), each channel divided by exp(b_c); measured, that extrapolation to
//   code 255 was off by 0.02 to 0.3 in log on synthetic brackets.
// The model (g(1) = 0) is then fitted to the normalised table over those codes.
//
// Debevec's solve: the paper's hat weight by default (zero at codes 0 and 255), OpenCV's
// CalibrateDebevec (the thesis's call; 1 there) selectable, and samples whose 5x5 box
// holds a clipped pixel count as clipped (a mean across a clipped edge is no code the
// camera gave).
//
// No exception leaves this API: failures are a false ok and a specific message.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lumicap/radiometry.h"

namespace lumicap {

struct BracketImage {
  const std::uint8_t* pixels = nullptr;  // rows top to bottom, no padding
  int width = 0, height = 0;
  int channels = 3;                      // 3 (RGB8) or 4 (RGBA8, alpha ignored)
};

struct PixelShift {
  int dx = 0, dy = 0;
  bool operator==(const PixelShift& o) const { return dx == o.dx && dy == o.dy; }
  bool operator!=(const PixelShift& o) const { return !(*this == o); }
};

// Whose weights Debevec's solve uses: OpenCV's CalibrateDebevec (the thesis's call, codes 0
// and 255 weighed 1) or the paper's (zero there; the .cpp says why that is the default).
enum class DebevecWeights { OpenCv, Paper };

struct BracketOptions {
  int mtbMaxBits = 6;         // AlignMTB pyramid depth: searches up to +-(2^bits - 1) pixels
  int mtbExcludeRange = 4;    // AlignMTB: codes this close to the median are left out of the bitmaps
  double maxShiftFraction = 0.1;       // a shift beyond this share of the smaller side is refused
  double minOverlapFraction = 0.6;     // the common area after shifting, as a share of the frame
  double maxBitmapDisagreement = 0.2;  // after alignment: share of the confident bitmap pixels that differ
  // Sample pixels for CalibrateDebevec, chosen as Debevec and Malik suggest (see the
  // .cpp): OpenCV's default count; its cost grows as the cube (an SVD of 3N + 257 rows).
  int debevecSamples = 70;
  // Smoothness weight. OpenCV's default is 10; measured on synthetic sRGB brackets of
  // 5x5-averaged samples, 30 gave 0.010..0.025 log-RMSE per channel where 10 gave
  // 0.012..0.032 and 3 gave 0.028..0.058.
  double debevecLambda = 30.0;
  DebevecWeights debevecWeights = DebevecWeights::Paper;
  int fitLowCode = 10, fitHighCode = 245;  // codes of the normalising fit
  int terms = kDefaultResponseTerms;       // K of the fitted model
};

struct BracketAlignment {
  bool ok = false;
  std::string message;
  int reference = 0;                // the frame the others are aligned to: the middle one (as AlignMTB::process)
  std::vector<PixelShift> shifts;   // per frame: AlignMTB's shift (shiftMat) that aligns it to the reference
  double overlapFraction = 0;       // area common to every shifted frame / frame area
  double bitmapDisagreement = 0;    // worst frame: confident threshold-bitmap pixels that differ from the reference's
};

struct BracketCalibration {
  bool ok = false;
  std::string message;
  ResponseTable inverse{};           // Debevec's f^-1 per channel and code, normalised as above
  ResponseModel model;               // the fit of the model to it (g(1) = 0)
  std::array<double, 3> fitRmsLog{}; // RMS of log(inverse) - g over the fitted codes, per channel
  bool normalisedByClipping = false; // f^-1 = 1 where the bracket clips; false: by the fit's extrapolation
  BracketAlignment alignment;
};

// Alignment alone (also exposed for tests). Needs >= 2 frames of one size.
BracketAlignment alignBracketMtb(const std::vector<BracketImage>& images, const BracketOptions& options = {});

// >= 3 frames of one size with their exposure times (seconds, or any consistent unit).
BracketCalibration calibrateFromBracket(const std::vector<BracketImage>& images, const std::vector<double>& exposureSeconds,
                                        const BracketOptions& options = {});

}  // namespace lumicap
