// Rotate v by unit quaternion q = (x, y, z, w): v + w t + q.xyz x t, t = 2 q.xyz x v.
vec3 quatRotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}
