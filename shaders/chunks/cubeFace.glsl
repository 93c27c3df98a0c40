// Cube-map face geometry in the OpenGL convention (OpenGL 4.6, table 8.19), built from
// the face table the program loader injects (CUBE_FACE_*, web/src/common/cubeFaces.ts).
// Faces: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z. A face point (s, t) in [-1, 1]^2 has
// direction major + s sAxis + t tAxis; texel (i, j) of an N-texel face has its centre at
// s = (2i + 1)/N - 1, t = (2j + 1)/N - 1 (row j = 0 is the first row).
const vec3 kCubeFaceMajor[6] = CUBE_FACE_MAJOR;
const vec3 kCubeFaceSAxis[6] = CUBE_FACE_S_AXIS;
const vec3 kCubeFaceTAxis[6] = CUBE_FACE_T_AXIS;

vec3 cubeFaceDirection(int face, float s, float t) {
  return kCubeFaceMajor[face] + s * kCubeFaceSAxis[face] + t * kCubeFaceTAxis[face];
}

// Direction through the centre of the texel under gl_FragCoord when rendering face
// `face` of an N x N face (gl_FragCoord row 0 = face row 0).
vec3 faceTexelDirection(int face, float faceSize) {
  vec2 st = gl_FragCoord.xy * (2.0 / faceSize) - 1.0;
  return normalize(cubeFaceDirection(face, st.x, st.y));
}

// Solid angle of the face rectangle [s0, s1] x [t0, t1] (steradians). One-argument
// atan (the second argument, sqrt(...), is positive, so it equals atan2): the two-argument
// form returned values off by +-pi on SwiftShader for corners at multiples of 1/4 (the
// hole fill's 8-texel pyramid level), which made its weights negative.
float cornerArea(float x, float y) { return atan(x * y / sqrt(x * x + y * y + 1.0)); }
float texelSolidAngle(vec2 st0, vec2 st1) {
  return cornerArea(st1.x, st1.y) - cornerArea(st0.x, st1.y) - cornerArea(st1.x, st0.y) + cornerArea(st0.x, st0.y);
}
