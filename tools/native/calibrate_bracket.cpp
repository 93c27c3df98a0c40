// Native half of the test that the wasm core's bracket calibration (AlignMTB +
// CalibrateDebevec, lumicap/bracket_calibration.h) equals native OpenCV's on the same
// bracket (tests/unit/radiometry.test.ts runs the wasm half).
// Usage: lumicap_calibrate_bracket [--opencv] <bracket.rgba> <width> <height> <seconds>...
//   bracket.rgba: the images as RGBA8, rows top-down, one after another;
//   --opencv: Debevec's solve by OpenCV's CalibrateDebevec (default: the paper's weights).
// Prints one JSON line: {"ok":true,"message":"","inverse":[[256 R],[256 G],[256 B]],"shifts":[[dx,dy],...]}
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "lumicap/bracket_calibration.h"

int main(int argc, char** argv) {
  lumicap::BracketOptions options;
  if (argc > 1 && std::string(argv[1]) == "--opencv") {
    options.debevecWeights = lumicap::DebevecWeights::OpenCv;
    ++argv, --argc;
  }
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s [--opencv] <bracket.rgba> <width> <height> <seconds>...\n", argv[0]);
    return 2;
  }
  const int w = std::atoi(argv[2]);
  const int h = std::atoi(argv[3]);
  std::vector<double> seconds;
  for (int i = 4; i < argc; ++i) seconds.push_back(std::atof(argv[i]));
  const std::size_t frame = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4;
  std::vector<std::uint8_t> bytes(frame * seconds.size());
  std::ifstream in(argv[1], std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    std::fprintf(stderr, "%s: could not read %zu %dx%d RGBA8 images\n", argv[1], seconds.size(), w, h);
    return 1;
  }
  std::vector<lumicap::BracketImage> images;
  for (std::size_t i = 0; i < seconds.size(); ++i) images.push_back({bytes.data() + i * frame, w, h, 4});
  const auto r = lumicap::calibrateFromBracket(images, seconds, options);
  std::printf("{\"ok\":%s,\"message\":\"%s\",\"inverse\":[", r.ok ? "true" : "false", r.message.c_str());
  for (int c = 0; c < 3; ++c) {
    std::printf("%s[", c ? "," : "");
    for (int code = 0; code < 256; ++code) std::printf("%s%.17g", code ? "," : "", r.inverse[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)]);
    std::printf("]");
  }
  std::printf("],\"shifts\":[");
  for (std::size_t i = 0; i < r.alignment.shifts.size(); ++i) std::printf("%s[%d,%d]", i ? "," : "", r.alignment.shifts[i].dx, r.alignment.shifts[i].dy);
  std::printf("]}\n");
  return 0;
}
