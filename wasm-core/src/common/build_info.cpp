#include "lumicap/build_info.h"

#include <opencv2/core/utility.hpp>

namespace lumicap {

BuildInfo buildInfo() {
  BuildInfo info;
  info.coreVersion = LUMICAP_VERSION;
  info.opencvVersion = cv::getVersionString();
#if defined(__clang__)
  info.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  info.compiler = std::string("gcc ") + __VERSION__;
#else
  info.compiler = "unknown";
#endif
#ifdef NDEBUG
  info.buildType = "release";
#else
  info.buildType = "debug";
#endif
#if defined(__wasm32__)
  info.target = "wasm32";
#else
  info.target = "native";
#endif
  return info;
}

}  // namespace lumicap
