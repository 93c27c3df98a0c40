// Cube-map face geometry in the OpenGL convention (OpenGL 4.6, table 8.19), the same
// as wasm-core/src/grid/cube_faces.cpp. Faces: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z.
// s, t in [-1, 1] are sc/|ma| and tc/|ma|; texel (i, j) of an N-texel face has its
// centre at s = (2i + 1)/N - 1, t = (2j + 1)/N - 1 (row j = 0 is the first row).
vec3 cubeFaceDirection(int face, float s, float t) {
  if (face == 0) return vec3(1.0, -t, -s);
  if (face == 1) return vec3(-1.0, -t, s);
  if (face == 2) return vec3(s, 1.0, t);
  if (face == 3) return vec3(s, -1.0, -t);
  if (face == 4) return vec3(s, -t, 1.0);
  return vec3(-s, -t, -1.0);
}

// Direction through the centre of the texel under gl_FragCoord when rendering face
// `face` of an N x N face (gl_FragCoord row 0 = face row 0).
vec3 faceTexelDirection(int face, float faceSize) {
  vec2 st = gl_FragCoord.xy * (2.0 / faceSize) - 1.0;
  return normalize(cubeFaceDirection(face, st.x, st.y));
}

// Solid angle of the face rectangle [s0, s1] x [t0, t1] (steradians).
float cornerArea(float x, float y) { return atan(x * y, sqrt(x * x + y * y + 1.0)); }
float texelSolidAngle(vec2 st0, vec2 st1) {
  return cornerArea(st1.x, st1.y) - cornerArea(st0.x, st1.y) - cornerArea(st1.x, st0.y) + cornerArea(st0.x, st0.y);
}
