#version 300 es
// Extraction (thesis 4.5.3): radiance = RGB / A where A is above a small threshold
// (or RGB / per-channel sums, see projectAccumulate.frag),
// blended towards the ambient colour where coverage is low (empty texels get the
// ambient colour, so the map is usable after the first build). Coverage is the
// summed border falloff times a gain, clamped to 1; it goes to alpha. The gain makes
// the blend to ambient narrower than the falloff ramp that blends images: with gain 1
// (the thesis) texels near the edge of everything seen are mostly ambient although
// they hold data (they made our log-radiance error 0.24 instead of 0.05 on a test scene).
precision highp float;
precision highp int;
precision highp sampler2DArray;

uniform sampler2DArray uAccumulation;
uniform sampler2DArray uFalloff;
uniform sampler2D uAmbientSums;  // 6 x 1, (sum radiance * w, sum w) per face
uniform vec3 uAmbientOverride;   // used when uUseAmbientOverride = 1 (a source's own estimate)
uniform int uUseAmbientOverride;
uniform int uMode;               // 0 HDR, 1 SDR
uniform int uFace;
uniform float uMinWeight;
uniform int uPerChannel;          // 1: divide each channel by its own sum of w t^2
uniform float uCoverageGain;      // coverage = clamp(gain * summed falloff, 0, 1)

out vec4 outRadiance;

void main() {
  vec4 sums = vec4(0.0);
  for (int f = 0; f < 6; f++) sums += texelFetch(uAmbientSums, ivec2(f, 0), 0);
  vec3 ambient = uUseAmbientOverride != 0 ? uAmbientOverride : (sums.a > 0.0 ? sums.rgb / sums.a : vec3(0.0));
  ivec3 texel = ivec3(ivec2(gl_FragCoord.xy), uFace);
  vec4 a = texelFetch(uAccumulation, texel, 0);
  vec3 radiance = ambient;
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
  outRadiance = vec4(mix(ambient, radiance, coverage), coverage);
}
