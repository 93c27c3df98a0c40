// Native half of the ECC alignment benchmark (tools/bench/main.ts runs the wasm half
// on the same image pair and prints the ratio): lumicap::alignEcc (OpenCV's
// findTransformECC, homography) on a pair read from a file of two float32 images.
// Usage: lumicap_bench_ecc <pair.f32> <width> <height> <repetitions>
// Prints one JSON line: {"repetitions":N,"msPerAlign":X,"ok":true,"correlation":C,"warp":[...]}
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "lumicap/alignment.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s <pair.f32> <width> <height> <repetitions>\n", argv[0]);
    return 2;
  }
  const int w = std::atoi(argv[2]);
  const int h = std::atoi(argv[3]);
  const int reps = std::max(1, std::atoi(argv[4]));
  std::vector<float> pair(static_cast<std::size_t>(w) * h * 2);
  std::ifstream in(argv[1], std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(pair.data()), static_cast<std::streamsize>(pair.size() * sizeof(float)))) {
    std::fprintf(stderr, "%s: could not read two %dx%d float32 images\n", argv[1], w, h);
    return 1;
  }
  const lumicap::GrayImageView templ{pair.data(), w, h};
  const lumicap::GrayImageView input{pair.data() + static_cast<std::size_t>(w) * h, w, h};
  lumicap::EccOptions options;  // homography, 200 iterations, epsilon 1e-7: the binding's defaults in the bench
  lumicap::EccResult r = lumicap::alignEcc(templ, input, options);  // warm-up
  std::vector<double> ms;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = lumicap::alignEcc(templ, input, options);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("{\"repetitions\":%d,\"msPerAlign\":%.4f,\"ok\":%s,\"correlation\":%.9f,\"warp\":[", reps, ms[ms.size() / 2], r.ok ? "true" : "false", r.correlation);
  for (int i = 0; i < 9; ++i) std::printf("%s%.9g", i ? "," : "", r.warp[static_cast<std::size_t>(i)]);
  std::printf("]}\n");
  return r.ok ? 0 : 1;
}
