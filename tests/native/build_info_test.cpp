#include <gtest/gtest.h>

#include <opencv2/core/version.hpp>

#include "lumicap/build_info.h"

TEST(BuildInfo, ReportsTheLinkedOpenCvAndTarget) {
  const auto info = lumicap::buildInfo();
  EXPECT_EQ(info.opencvVersion, CV_VERSION);
  EXPECT_EQ(info.opencvVersion.rfind("4.6.", 0), 0u) << "the project pins OpenCV 4.6";
#if defined(__wasm32__)
  EXPECT_EQ(info.target, "wasm32");
#else
  EXPECT_EQ(info.target, "native");
#endif
  EXPECT_FALSE(info.coreVersion.empty());
}
