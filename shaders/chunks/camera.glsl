// Pinhole projection of a world direction into a camera image (web/src/sources/frame.ts
// conventions: the camera looks down -Z, image y down, intrinsics in pixels).
// Returns false for directions behind the camera; uv is in pixels.
bool projectToImage(vec4 cameraFromWorld, vec4 intrinsics, vec3 dir, out vec2 uv) {
  vec3 c = quatRotate(cameraFromWorld, dir);
  if (c.z >= -1e-6) return false;
  uv = vec2(intrinsics.z + intrinsics.x * (c.x / -c.z), intrinsics.w - intrinsics.y * (c.y / -c.z));
  return true;
}
