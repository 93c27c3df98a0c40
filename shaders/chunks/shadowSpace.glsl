// The ground shadow's light spaces (web/src/render/groundShadow.ts): an orthographic view
// towards the light l (unit, from the object to the light) fitted to the object's bounding
// sphere (centre c, radius r): x and y across the light, z the depth from the light's side,
// each in [-1, 1] inside the sphere. One basis for the shadow maps and their readers.
vec3 shadowSpace(vec3 p, vec3 l, vec3 c, float r) {
  vec3 u = normalize(cross(abs(l.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0), l));
  vec3 v = cross(l, u);
  vec3 q = (p - c) / r;
  return vec3(dot(q, u), dot(q, v), -dot(q, l));
}

// The direction of shadow map `layer`: the hemisphere's cells first, then the compact
// sources (compactSources.glsl's layout: power and index in [k], direction in [COUNT + k]).
// w: 0 for a source slot without a light (index -1, or nothing written: no power).
vec4 shadowDirection(int layer, vec4 sources[2 * COMPACT_SOURCE_COUNT]) {
  const vec3 cells[GROUND_SHADOW_DIRECTIONS] = GROUND_SHADOW_DIRECTION_TABLE;
  if (layer < GROUND_SHADOW_DIRECTIONS) return vec4(cells[layer], 1.0);
  int k = layer - GROUND_SHADOW_DIRECTIONS;
  if (sources[k].a < 0.0 || dot(sources[k].rgb, vec3(1.0)) <= 0.0 || dot(sources[COMPACT_SOURCE_COUNT + k].xyz, sources[COMPACT_SOURCE_COUNT + k].xyz) < 0.25) return vec4(0.0, 1.0, 0.0, 0.0);
  return vec4(normalize(sources[COMPACT_SOURCE_COUNT + k].xyz), 1.0);
}
