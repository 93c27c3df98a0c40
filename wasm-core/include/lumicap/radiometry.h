#pragma once
// Radiometric self-calibration from overlapping images: per-image relative exposure and
// a per-channel inverse camera response, from small thumbnails of the kept images.
//
// Why: WebXR gives camera images with no exposure time and no response curve. The
// capture treats every kept image as taken at its probe centre (pure rotation, distant
// scene: probe_grid.h), so two images that overlap in direction see the same radiance
// there, and in the linear domain their ratio over the overlap is their exposure ratio.
//
// Image model, per channel c of a pixel seeing radiance L in an image of exposure t:
//   y = f_c(t L) + noise, 8-bit quantised, y = code / 255,
// f_c monotonic, f_c(0) = 0, f_c(x >= 1) = 1 (code 255): every channel clips at linear 1.
//
// Inverse response: the generalised-gamma form applied to f^-1 (Ng, Chang and Tsui 2007,
// "Using geometry invariants for camera response function estimation", CVPR):
//   g_c(y) = log f_c^-1(y) = log(y) * sum_{k=0}^{K-1} a_{c,k} y^k,   y in (0, 1],
// K = 5 by default (its best fit over codes 16..240 is within 0.022 in log f^-1 of sRGB,
// an S-curve, per-channel S-curves and a strong highlight shoulder; K = 4 within 0.032).
// g_c(1) = 0 by construction, i.e. f_c^-1(1) = 1 for every channel. Image ratios only
// ever see differences g_c(y_i) - g_c(y_j), so each channel's additive constant in g_c
// (its linear scale, i.e. its white-balance gain) is not observable from the data;
// fixing f_c^-1(1) = 1 chooses it so that all channels clip at the same linear level,
// which is how the rest of the pipeline reads codes (255 is linear 1.0 in every channel).
//
// Pixels: pixel (x, y) of a W x H thumbnail covers [x, x+1) x [y, y+1) in the units of
// its Intrinsics (row 0 at the top), its centre is (x + 0.5, y + 0.5); a camera-space
// direction (X, Y, Z), Z < 0, projects to u = cx + fx X / -Z, v = cy - fy Y / -Z (the
// scheduler's convention). A thumbnail of a W x H image box-filtered by s has intrinsics
// fx / s, fy / s, cx / s, cy / s.
//
// The solve (equations and measurements in radiometry_store.cpp). Unknowns: e_i = log t_i
// for the images of unknown exposure and, when the response is solved, the 3K
// coefficients a. For every correspondence (a pixel of image i sampled in image j
// through the rotation poses) and channel:
//   g_c(y_i) - g_c(y_j) - e_i + e_j = 0,   linear in all unknowns.
// Gauges: e = 0 for the first image (store order) of each connected component of the
// overlap graph, or, when the component has images of known exposure, those are fixed
// at log seconds instead (then its exposures are absolute log seconds); g_c(1) = 0 is
// built into the model.
//
// WHAT THE DATA CANNOT DETERMINE. The equations see differences only, so:
// - THE EXPONENTIAL AMBIGUITY (Grossberg and Nayar 2003, "What can be known about the
//   radiometric response from images?"; the reason Mitsunaga and Nayar 1999 need rough
//   exposure ratios): with unknown exposures, (gamma g, gamma e) fits the data exactly as
//   well as (g, e) for any gamma > 0, i.e. f^-1 -> (f^-1)^gamma with t -> t^gamma. Any
//   regulariser that scales with g would drive the solution to g = 0.
// - a constant per channel b_c: g_c + b_c fits equally well (this is the channel's
//   linear scale). g_c(1) = 0 fixes it only by extrapolating from the highest usable
//   code (249) to 255, and curves that compress much of their range into the last codes
//   defeat that: an S-curve (a = 1.6) has log f^-1(249/255) = -0.21, and its extrapolated
//   offset was off by 0.07 to 0.13 while the solved shape modulo constants was within
//   0.002 (measured on our synthetic sequences).
// Both are therefore fixed explicitly:
//   1. the shape is solved without any gauge on it: the errors-in-variables (total least
//      squares) solution, the smallest generalised eigenvector of the normal matrix
//      reduced to a (exposures eliminated) against the noise covariance of the
//      regressors. It has an arbitrary scale. (Plain least squares, e.g. with the
//      constraint mean_c g_c(128/255) = mean_c g_prior,c(128/255), is biased by the code
//      noise in g(y): measured 0.025 in log f^-1 on box-filtered 64x48 thumbnails of an
//      sRGB camera, 0.39 with five times the noise, against 0.008 for this.)
//   2. gamma and the offsets b_c are the ones that best match the prior, closed form:
//        min_{gamma, b} sum_{c, codes 16..240} (gamma g_c + b_c - g_prior,c)^2,
//      then the model (g(1) = 0) is fitted to gamma g_c + b_c over codes 16..240. If no
//      monotonic model reaches the prior's offsets, the offsets are the model's own
//      extrapolation (result.message says so), with the same gamma.
// The prior is sRGB unless the caller passes a calibration (e.g. from a bracket,
// bracket_calibration.h), whose scale and offsets are then right up to its own
// accuracy; with the sRGB prior they are only as right as the camera is sRGB-like (the
// shape and the exposure ratios are right regardless, up to gamma). Exception: when a
// connected component has known exposures spanning at least minExposureSpanStops, the
// data determine gamma (the least-squares slope of the known log exposures against the
// solved ones); only the offsets come from the prior then. One known exposure, or
// several equal ones, fixes the offset of e only, not gamma.
// Monotonicity (g_c' > 0 on codes 1..254) is checked; a non-monotonic shape is refitted
// by least squares with the constraint above, a mild pull towards the prior (priorPull,
// in the constraint's gauge, so it cannot collapse g) and penalties on g_c' where it is
// not positive; if that fails too the response stays the prior and the message says
// why. A non-monotonic response is never returned.
//
// When solveResponse is false, or the exposures of every component span less than
// minExposureSpanStops (the response is not observable: every pair compares nearly the
// same codes), or the samples cover too few distinct codes, the response is the prior
// exactly and only exposures are solved: per pair a robust (median) log-ratio of the
// linearised values, then least squares on e_i - e_j = r_ij with iteratively reweighted
// (Cauchy) weights and pair rejection: the gain compensation of Brown and Lowe 2007
// ("Automatic panoramic image stitching using invariant features", section 6), with the
// gauge images fixed instead of a gain prior. The final exposures of a response solve
// are computed the same way, with the solved response.
//
// No exception leaves this API: failures are a false ok / a non-empty message.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "lumicap/frame.h"

namespace lumicap {

constexpr int kCodeCount = 256;
constexpr int kMaxResponseTerms = 8;
constexpr int kDefaultResponseTerms = 5;

// f_c^-1(code / 255) by channel (R, G, B) and code; code 0 maps to 0.
using ResponseTable = std::array<std::array<double, kCodeCount>, 3>;

struct ResponseFit;

// Per-channel inverse response g_c(y) = log(y) sum_k a[c][k] y^k (see above).
struct ResponseModel {
  int terms = kDefaultResponseTerms;                          // K, 1..kMaxResponseTerms
  std::array<std::array<double, kMaxResponseTerms>, 3> a{};  // a[c][k] for k < terms; the rest unused

  // The sRGB EOTF (IEC 61966-2-1) fitted over codes 16..240 (K = 5: RMS 0.0064 in log f^-1).
  static ResponseModel srgb(int terms = kDefaultResponseTerms);
  // f^-1(y) = y^exponent in every channel (exact: a_0 = exponent).
  static ResponseModel gamma(double exponent, int terms = kDefaultResponseTerms);
  // Least-squares fit of the model to a table of f^-1 over codes loCode..hiCode where
  // the table is finite and positive (e.g. a bracket calibration, or sRGB as the prior).
  static ResponseFit fromTable(const ResponseTable& inverse, int terms = kDefaultResponseTerms, int loCode = 16,
                               int hiCode = 240);

  double logInverse(int channel, double y) const;       // g_c(y), y in (0, 1]
  double logInverseSlope(int channel, double y) const;  // g_c'(y) = d g_c / d y
  ResponseTable inverseTable() const;                   // exp(g_c(code / 255)); code 0 -> 0
  // Empty when terms is 1..kMaxResponseTerms and the used coefficients are finite.
  std::string validate() const;
  // Empty when g_c'(code / 255) > 0 for every channel and code in loCode..hiCode, else
  // the first channel and code where it is not.
  std::string checkMonotonic(int loCode = 1, int hiCode = 254) const;
};

struct ResponseFit {
  bool ok = false;
  std::string message;  // why not ok
  ResponseModel model;
  std::array<double, 3> rmsLog{};     // per channel, RMS of g_c - log(table) over the fitted codes
  std::array<double, 3> maxAbsLog{};  // per channel, largest |g_c - log(table)| there
};

struct RadiometryOptions {
  bool solveResponse = true;
  ResponseModel prior = ResponseModel::srgb();  // its terms are the solved model's K
  double minExposureSpanStops = 1.0;  // below this spread the response is not observable: it stays the prior
  int maxSamplesPerPair = 64;         // correspondences per overlapping pair (evenly spread over the overlap)
  int maxPairsPerImage = 8;           // each image is paired with its nearest overlapping images by optical axis
  int lowCode = 6, highCode = 249;    // a sample is used when every channel of both pixels is in [lowCode, highCode]
  double crossGroupWeight = 0.25;     // pairs from different groups (probes): parallax, so weighted lower
  // true: inverse-variance weights from quantisation and local 3x3 variance (box
  // filtering and pose error hurt textured regions), medians per pair, Cauchy IRLS and
  // pair rejection. false: plain least squares on means with uniform weights (only
  // useful to compare against).
  bool robust = true;
  int robustIterations = 3;  // IRLS passes of each solve (measured: 2..4 give the same curves within 0.001)
  // Monotonic refit only (see above): pull of g_c towards the prior at 31 codes (8, 16,
  // .. 248) in the gauge of its constraint, as a fraction of the total data weight.
  // 0 disables it.
  double priorPull = 1e-3;
};

struct ImageExposure {
  std::int64_t id = 0;
  double logExposure = 0;  // natural log of t, in its component's gauge (see above)
  int component = 0;       // connected component of the overlap graph; 0 holds the first image
  int pairs = 0;           // pairs with usable samples it took part in (after rejection)
  bool known = false;      // given to addImage (fixed), not estimated
};

struct RadiometryResult {
  bool ok = false;
  std::string message;  // why not ok; when ok, a note (e.g. why the response stayed the prior) or empty
  std::vector<ImageExposure> images;  // store order
  ResponseModel response;             // the prior unless responseSolved
  bool responseSolved = false;
  bool scaleFromData = false;     // gamma came from known exposures, not from the prior
  double exposureSpanStops = 0;   // largest spread of log2 t within one component
  int pairs = 0;                  // pairs used
  int rejectedPairs = 0;          // pairs dropped as outliers (misregistered, moving content)
  int samples = 0;                // correspondences in the pairs used
  double residualRms = 0;         // RMS of g_c(y_i) - g_c(y_j) - e_i + e_j over them (natural log)
  int components = 0;             // connected components of the overlap graph (isolated images count)
};

// The options an exposure estimate samples with (RadiometryOptions' fields of the same
// names): what a solve hands on besides its result.
struct SamplingOptions {
  int maxSamplesPerPair = 64;
  int maxPairsPerImage = 8;
  int lowCode = 6, highCode = 249;
  double crossGroupWeight = 0.25;
  bool robust = true;
  static SamplingOptions of(const RadiometryOptions& options);
};

// A new frame's exposure against the stored images with the current solve.
struct ExposureEstimate {
  bool ok = false;
  std::string message;
  double logExposure = 0;     // in the gauge of the component it overlaps most
  int overlappingImages = 0;  // solved images that gave samples
  int samples = 0;
};

class RadiometryStore {
 public:
  // Stores a copy of the thumbnail (RGB8, 3 bytes per pixel, rows top to bottom, no
  // padding). knownExposureSeconds: 0 = unknown, else fixed at that value. group: the
  // probe the image belongs to. Empty string on success, else why it was refused (the
  // store is then unchanged).
  std::string addImage(std::int64_t id, const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb,
                       int width, int height, double knownExposureSeconds = 0.0, int group = 0);
  bool removeImage(std::int64_t id);  // false if absent
  bool hasImage(std::int64_t id) const;
  int imageCount() const { return static_cast<int>(mImages.size()); }

  // Joint solve over every stored image; also becomes current(). Measured natively (on a
  // shared 2-core machine): 160 thumbnails of 64x48 in 45..60 ms, 500 in 0.3 s (0.09 s
  // without the response).
  RadiometryResult solve(const RadiometryOptions& options = {});

  // The frame's log exposure from its overlaps with the images of current() (images
  // added after that solve are not used), with current()'s response and the options of
  // that solve: a weighted median of g(y_frame) - g(y_stored) + e_stored over its
  // overlaps with the maxPairsPerImage nearest solved images. Cheap (64x48: at most 0.7 ms
  // natively in our test, about 500 samples), for scheduling (ExposureSource::Estimated).
  ExposureEstimate estimateExposure(const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb,
                                    int width, int height, int group = 0) const;

  const RadiometryResult& current() const { return mCurrent; }
  // Takes a solve made elsewhere as current(), as solve() would have left it: a store
  // holding the same images (a worker's, issue #16) then estimates frames exactly as the
  // solving store does, without solving (so without OpenCV) itself.
  void adopt(const RadiometryResult& result, const SamplingOptions& sampling);

  struct StoredImage {
    std::int64_t id = 0;
    int group = 0;
    double knownExposureSeconds = 0;
    glm::dmat3 worldFromCamera{1.0};
    glm::dvec3 axis{0, 0, -1};    // view direction in the world
    double halfDiagonalRadians = 0;  // angle from the axis to the farthest image corner
    Intrinsics intrinsics;
    std::vector<std::uint8_t> rgb;
    std::vector<float> localVariance;  // per pixel: largest channel variance of its 3x3 neighbourhood, code^2
  };

 private:
  RadiometryResult solveImpl(const RadiometryOptions& options);
  ExposureEstimate estimateImpl(const Pose& worldFromCamera, const Intrinsics& intrinsics, const std::uint8_t* rgb, int width, int height,
                                int group) const;

  std::vector<StoredImage> mImages;
  std::unordered_map<std::int64_t, std::size_t> mIndex;  // id -> position in mImages
  RadiometryResult mCurrent;
  SamplingOptions mCurrentSampling;  // not RadiometryOptions: its sRGB prior is an OpenCV fit
  // The last good solve's response as lookup tables (the .cpp's ModelTables), made once
  // per solve for estimateExposure, which runs per frame.
  struct CurrentTables;
  std::shared_ptr<const CurrentTables> mCurrentTables;
};

}  // namespace lumicap
