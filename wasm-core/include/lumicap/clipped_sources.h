#pragma once
// Light the camera could not measure: clipped suns and lamps in a probe's radiance map.
//
// Why: a sun or a bare bulb saturates the sensor even at the shortest exposure, so the
// HDR accumulation only knows a lower bound there (the clip level over the exposure),
// however many exposures it combines. That light is most of the irradiance of a sunny
// scene and all of its sharp highlights.
//
// Input: a cube map (face-major, texel (i, j) of face f at index f n^2 + j n + i, its
// centre at s = (2i + 1) / n - 1, t = (2j + 1) / n - 1 of cube_faces.h) of linear
// radiance, and per texel the channels that were saturated in every image that saw it
// (bit c of `clipped`, from the capture's accumulation).
//
// Method, per connected region of texels with any channel clipped (connectivity crosses
// face edges and bridges one-texel gaps):
//   1. direction: the solid-angle-weighted centroid of the region; its size: its solid
//      angle and equivalent radius rho = acos(1 - Omega / 2pi); its solidity: its share
//      of the seen texels within its reach (the farthest of its texel centres from the
//      centroid). A clipped sun or lamp is one solid patch (everything brighter than the
//      clip level around a monotone peak); a bright extended area seen clipped only in
//      some places (sky through a window, a dawn glow: the texels only long exposures
//      reached) makes a patchy region, interleaved with unclipped texels that are often
//      brighter than its own lower bound. npm run eval: the true suns of rooitou_park
//      0.92-1.0 (of the texels within rho), the false ones on lebombo, kiara and rooitou
//      0.04-0.47. Patchy regions keep their lower bound.
//   2. compact regions (rho <= compactRadiusDegrees) are modelled as a disc source with
//      a circumsolar aureole, the sunshape of Buie, Monger and Dey 2003 ("Sunshape
//      distributions for terrestrial solar simulations", Solar Energy 74(2)), theta in
//      milliradians from the centre, relative to the disc centre:
//        disc     phi(theta) = cos(0.326 theta) / cos(0.308 theta),  theta <= 4.65 mrad
//        aureole  phi(theta) = exp(kappa) theta^gamma,               theta >  4.65 mrad
//        kappa = 0.9 ln(13.5 chi) chi^-0.3,  gamma = 2.2 ln(0.52 chi) chi^0.43 - 0.1,
//      chi the circumsolar ratio (aureole energy within 43.6 mrad over disc + aureole).
//      The disc subtends 0.53 degrees (the sun's; the same prior for a lamp, whose size
//      the pixels cannot tell once it is clipped: only its energy matters to lighting
//      at the roughness the map is read at). The unclipped, covered texels of an annulus
//      around the region (from its edge out to annulusDegrees beyond it) fix the scale:
//      L(theta) = floor + S phi(theta), S and floor by least squares over the annulus's
//      rings (medians per ring, robust to objects in front of the sky), chi fixed at
//      circumsolarRatio (0.05: a clear sky; the fitted aureole slope of real panoramas
//      is flattened by their capture's own blur and glare, so fitting chi to it is
//      unstable: a slope of -1.7 reads as chi = 0.01 and a disc 100x too bright).
//      So the disc's radiance is whatever makes the aureole continue the measured
//      falloff (the surround's excess over the floor), bounded below by the clip level.
//      A region is modelled only when its surround shows an aureole: a fit within
//      maxFitRelativeRms, and the fitted profile at the region's edge at least
//      minAureoleShare aureole. At a clipped sun's boundary the aureole crosses the
//      clip level, far above its sky (a real sun is ~1e5 times its sky); where the floor
//      is as bright as the aureole there, the clipped spot barely stands out of a bright
//      surround (a clipped cloud, a glint, a dawn glow) and a disc would invent light.
//      npm run eval: rooitou_park's sun 0.85-0.95, the false ones on kiara 0.35-0.57.
//   3. extended regions (a window of clipped sky, a softbox) have no such model: their
//      texels keep the clip level, a lower bound, and the result says so.
// The estimate replaces, in clipped channels only, texel values below the model's mean
// over the texel (the disc's energy goes to the texels it overlaps, by supersampling);
// unclipped texels and channels are never changed, so a map without clipping comes
// back bit for bit. Texels the estimate changed get coverage (alpha) 0: an estimate is
// not data, and later hole fills must not spread a sun's energy into holes.
//
// Half-float maps hold at most 65504: where the disc's energy in one texel would exceed
// maxTexelRadiance, the energy around the centre is spread uniformly over the smallest
// set of nearest texels (unclipped ones included) that holds it below the cap
// (irradiance and rough reflections unchanged; a mirror sees a larger, dimmer sun).
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace lumicap {

struct ClippedSourceOptions {
  double compactRadiusDegrees = 3.0;   // equivalent radius up to which a region is a disc source
  // The surround fitted: from the region's edge out to annulusDegrees (at least three
  // texels) in rings of ringDegrees (at least half a texel). Near the source: the Buie
  // aureole is defined within 2.5 degrees of the centre, and real aureoles further out
  // decay slower (haze, the capture's own glare): fitted over 4 degrees, rooitou_park's
  // sun came out about twice too bright (npm run eval).
  double annulusDegrees = 1.5;
  double ringDegrees = 0.3;
  double circumsolarRatio = 0.05;      // chi of the Buie sunshape (clear sky)
  double minCoverage = 0.5;            // surround texels need at least this data coverage
  int minRings = 3;                    // fewer usable rings: lower bound only
  double maxFitRelativeRms = 0.05;     // a worse fit of the surround: no source, lower bound only
  double minAureoleShare = 0.75;       // the profile at the region's edge must be mostly aureole (see above)
  double minSolidity = 0.6;            // a region patchier than this is not one compact source
  double maxTexelRadiance = 60000.0;   // half-float headroom (65504)
};

struct ClippedSource {
  glm::dvec3 direction{0.0};        // unit, the region's centroid
  double regionSolidAngle = 0.0;    // sr, of the clipped texels
  double equivalentRadiusDegrees = 0.0;
  double solidity = 0.0;            // region texels / seen texels within its reach (1: one solid patch)
  bool modelled = false;            // false: lower bound kept (extended or no surround)
  glm::dvec3 clipLevel{0.0};        // mean measured value of the clipped texels (per channel; 0 where unclipped)
  glm::dvec3 discRadiance{0.0};     // estimated radiance at the disc centre, per channel
  glm::dvec3 measuredEnergy{0.0};   // sum of radiance x solid angle over the region as measured (the lower bound)
  glm::dvec3 energy{0.0};           // measuredEnergy plus what the estimate added (spread texels included)
  int rings = 0;                    // surround rings used in the fit
  double fitRelativeRms = 0.0;      // of the profile fit over the rings
  double aureoleShare = 0.0;        // of the fitted profile at the region's edge, the aureole's share
  int texelsChanged = 0;
  std::string note;                 // why not modelled, or the bound that applied
};

struct CubeMapView {
  int faceSize = 0;
  float* rgba = nullptr;              // 6 n^2 x 4 floats: radiance RGB, A = data coverage
  const std::uint8_t* clipped = nullptr;  // 6 n^2: bit c set when channel c clipped everywhere
};

// The Buie et al. 2003 sunshape, relative to the disc centre, theta in milliradians.
double buieSunshape(double thetaMilliradians, double circumsolarRatio);

// Finds the clipped regions, estimates each, and writes the estimate into map.rgba
// (clipped channels only, never lowering a value). Returns the regions, largest first.
std::vector<ClippedSource> estimateClippedSources(CubeMapView map, const ClippedSourceOptions& options = {});

}  // namespace lumicap
