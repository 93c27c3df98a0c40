// Native half of the per-frame core benchmark (tools/bench/core-per-frame.mjs runs
// the wasm half on the same trajectory formula and prints the ratio).
// Prints one JSON line: {"frames":N,"nsPerFrame":X,"kept":K,"probes":P}
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "lumicap/capture_scheduler.h"

using namespace lumicap;

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 200000;
  CaptureScheduler s;
  FrameInput f;
  f.intrinsics = {320.0 / std::tan(32.0 * M_PI / 180.0), 320.0 / std::tan(32.0 * M_PI / 180.0), 320, 240, 640, 480};
  f.capabilities.canSetExposure = true;
  int kept = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    // Same formula as tools/bench/core-per-frame.mjs: a slow walk looking around at 30 fps.
    const double t = i / 30.0;
    f.timestampSeconds = t;
    f.imageId = i;
    f.worldFromCamera.position = {1.2 * std::sin(0.05 * t), 1.5, 1.2 * std::cos(0.07 * t)};
    const glm::dquat yaw = glm::angleAxis(0.9 * t, glm::dvec3(0, 1, 0));
    const glm::dquat pitch = glm::angleAxis(0.5 * std::sin(0.37 * t), glm::dvec3(1, 0, 0));
    const glm::dquat roll = glm::angleAxis(0.2 * std::sin(0.9 * t), glm::dvec3(0, 0, 1));
    f.worldFromCamera.orientation = yaw * pitch * roll;
    const bool known = i % 2 == 0;
    f.exposure.seconds = known ? std::exp2(std::sin(0.13 * t) * 3.0) / 60.0 : 0.0;
    f.exposure.source = known ? ExposureSource::Metadata : ExposureSource::Unknown;
    kept += s.onFrame(f).keep;
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"frames\":%d,\"nsPerFrame\":%.1f,\"kept\":%d,\"probes\":%d}\n", frames, ns / frames, kept, s.probeCount());
  return 0;
}
