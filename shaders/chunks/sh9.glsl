// Real spherical harmonics up to band 2 (9 coefficients), Ramamoorthi and Hanrahan 2001,
// and irradiance from radiance coefficients: E(n) = sum_k A_band(k) L_k Y_k(n),
// A = (pi, 2 pi / 3, pi / 4). web/src/ibl/sh9.ts is the same on the CPU.
void sh9Basis(vec3 d, out float y[9]) {
  y[0] = 0.282094791773878;
  y[1] = 0.488602511902920 * d.y;
  y[2] = 0.488602511902920 * d.z;
  y[3] = 0.488602511902920 * d.x;
  y[4] = 1.092548430592079 * d.x * d.y;
  y[5] = 1.092548430592079 * d.y * d.z;
  y[6] = 0.315391565252520 * (3.0 * d.z * d.z - 1.0);
  y[7] = 1.092548430592079 * d.x * d.z;
  y[8] = 0.546274215296040 * (d.x * d.x - d.y * d.y);
}

// One basis function by index.
float sh9Component(int k, vec3 d) {
  if (k == 0) return 0.282094791773878;
  if (k == 1) return 0.488602511902920 * d.y;
  if (k == 2) return 0.488602511902920 * d.z;
  if (k == 3) return 0.488602511902920 * d.x;
  if (k == 4) return 1.092548430592079 * d.x * d.y;
  if (k == 5) return 1.092548430592079 * d.y * d.z;
  if (k == 6) return 0.315391565252520 * (3.0 * d.z * d.z - 1.0);
  if (k == 7) return 1.092548430592079 * d.x * d.z;
  return 0.546274215296040 * (d.x * d.x - d.y * d.y);
}

vec3 sh9Irradiance(vec3 L[9], vec3 n) {
  float y[9];
  sh9Basis(n, y);
  const float a0 = 3.141592653589793, a1 = 2.094395102393195, a2 = 0.785398163397448;
  return a0 * L[0] * y[0] + a1 * (L[1] * y[1] + L[2] * y[2] + L[3] * y[3]) +
         a2 * (L[4] * y[4] + L[5] * y[5] + L[6] * y[6] + L[7] * y[7] + L[8] * y[8]);
}
