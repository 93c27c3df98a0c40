#version 300 es
// Extraction (thesis 4.5.3): radiance = RGB / A where A is above a small threshold
// (or RGB / per-channel sums, see projectAccumulate.frag). Coverage is the summed
// border falloff times a gain, clamped to 1. The gain makes the blend narrower than
// the falloff ramp that blends images: with gain 1 (the thesis) texels near the edge of
// everything seen are mostly fill although they hold data (they made our log-radiance
// error 0.24 instead of 0.05 on a test scene).
//
// uOutput 0 (the thesis's flat fill): radiance blended towards the ambient colour where
//   coverage is low (empty texels get the ambient colour), coverage in alpha.
// uOutput 1 (the data layer of the hole fill, capture/holeFill.ts): the probe's own
//   radiance where it has data, else the data other maps hold for the direction: its
//   previous map (what evicted or lost images left in it), then the session's other
//   probes (distant-light assumption, the projection's own, thesis figure 3.4) weighted
//   by their coverage over squared distance; alpha = how much of the texel is data
//   (own coverage + (1 - own) x other coverage). Own data always wins where it has
//   full coverage: the others only fill (1 - own coverage).
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"

uniform sampler2DArray uAccumulation;
uniform sampler2DArray uFalloff;
uniform sampler2D uAmbientSums;  // 6 x 1, (sum radiance * w, sum w) per face
uniform vec3 uAmbientOverride;   // used when uUseAmbientOverride = 1 (a source's own estimate)
uniform int uUseAmbientOverride;
uniform int uMode;               // 0 HDR, 1 SDR
uniform int uFace;
uniform float uFaceSize;
uniform float uMinWeight;
uniform int uPerChannel;          // 1: divide each channel by its own sum of w t^2
uniform float uCoverageGain;      // coverage = clamp(gain * summed falloff, 0, 1)
uniform int uOutput;              // 0 radiance with flat ambient fill, 1 the fill's data layer
uniform samplerCube uPrevious;    // the probe's previous map (RGB radiance, A coverage)
uniform float uPreviousWeight;    // 1: use it, 0: none
uniform samplerCube uNeighbour0;  // other probes' maps
uniform samplerCube uNeighbour1;
uniform samplerCube uNeighbour2;
uniform samplerCube uNeighbour3;
uniform vec4 uNeighbourWeight;    // 1 / distance^2 per neighbour (m^-2), 0 for unused slots

out vec4 outRadiance;

void addNeighbour(samplerCube map, float weight, vec3 dir, inout vec3 sum, inout float wsum, inout float cover) {
  if (weight <= 0.0) return;
  vec4 v = textureLod(map, dir, 0.0);
  sum += v.rgb * v.a * weight;
  wsum += v.a * weight;
  cover = max(cover, v.a);
}

void main() {
  ivec3 texel = ivec3(ivec2(gl_FragCoord.xy), uFace);
  vec4 a = texelFetch(uAccumulation, texel, 0);
  vec3 radiance = vec3(0.0);
  float coverage = 0.0;
  if (uMode == 0) {
    if (a.a > uMinWeight) {
      vec4 fw = texelFetch(uFalloff, texel, 0);
      radiance = uPerChannel != 0 ? a.rgb / max(fw.gba, vec3(uMinWeight)) : a.rgb / a.a;
      coverage = clamp(uCoverageGain * fw.r, 0.0, 1.0);
    }
  } else if (a.a > 0.0) {
    radiance = a.rgb;
    coverage = 1.0;
  }
  if (uOutput == 0) {
    vec4 sums = vec4(0.0);
    for (int f = 0; f < 6; f++) sums += texelFetch(uAmbientSums, ivec2(f, 0), 0);
    vec3 ambient = uUseAmbientOverride != 0 ? uAmbientOverride : (sums.a > 0.0 ? sums.rgb / sums.a : vec3(0.0));
    outRadiance = vec4(mix(ambient, radiance, coverage), coverage);
    return;
  }
  vec3 dir = faceTexelDirection(uFace, uFaceSize);
  vec3 sum = vec3(0.0);
  float wsum = 0.0, cover = 0.0;
  addNeighbour(uNeighbour0, uNeighbourWeight.x, dir, sum, wsum, cover);
  addNeighbour(uNeighbour1, uNeighbourWeight.y, dir, sum, wsum, cover);
  addNeighbour(uNeighbour2, uNeighbourWeight.z, dir, sum, wsum, cover);
  addNeighbour(uNeighbour3, uNeighbourWeight.w, dir, sum, wsum, cover);
  vec3 other = wsum > 0.0 ? sum / wsum : vec3(0.0);
  if (uPreviousWeight > 0.0) {
    vec4 p = textureLod(uPrevious, dir, 0.0);
    other = cover > 0.0 ? mix(other, p.rgb, p.a) : p.rgb;
    cover = p.a + (1.0 - p.a) * cover;
  }
  float data = coverage + (1.0 - coverage) * cover;
  vec3 value = data > 0.0 ? (coverage * radiance + (1.0 - coverage) * cover * other) / data : vec3(0.0);
  // Bounded to half-float range: an infinity in the data layer would make the prior's
  // sums infinite and every hole NaN (the thesis's output above keeps its values as is).
  outRadiance = vec4(min(value, vec3(65000.0)), data);
}
