#pragma once
// What this build of the core is: shown by the app and checked by the tests.
#include <string>

namespace lumicap {

struct BuildInfo {
  std::string coreVersion;    // lumicap's own version (CMake project version)
  std::string opencvVersion;  // cv::getVersionString() of the linked OpenCV
  std::string compiler;       // compiler name and version
  std::string buildType;      // "release" or "debug"
  std::string target;         // "wasm32" or "native"
};

BuildInfo buildInfo();

}  // namespace lumicap
