#include "mmvo/pipeline/camera_selection.h"

#include <gtest/gtest.h>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

TEST(CameraSelection, TumCameraFromFolderName) {
  EXPECT_EQ(TumCameraFromFolderName("/data/rgbd_dataset_freiburg1_xyz"), "tum_fr1");
  EXPECT_EQ(TumCameraFromFolderName("/data/rgbd_dataset_freiburg3_long_office_household/"), "tum_fr3");
  EXPECT_EQ(TumCameraFromFolderName("../shared/data/tum_fr2_desk"), "tum_fr2");
  EXPECT_EQ(TumCameraFromFolderName("../shared/data/tum_fr1_rpy_head"), "tum_fr1");
  EXPECT_EQ(TumCameraFromFolderName("/data/fr12_something"), "");
  EXPECT_EQ(TumCameraFromFolderName("/data/my_robot_run"), "");
}

TEST(CameraSelection, FlagWinsAndNamesResolve) {
  EXPECT_NE(ResolveCameraFile("/data/rgbd_dataset_freiburg1_xyz", "tum_fr3", nullptr).find("cameras/tum_fr3.yaml"),
            std::string::npos);
  EXPECT_NE(ResolveCameraFile("/data/run", "indoormcd_front", nullptr).find("indoormcd_front.yaml"), std::string::npos);
  EXPECT_NE(ResolveCameraFile("/data/rgbd_dataset_freiburg2_desk", "", nullptr).find("tum_fr2.yaml"),
            std::string::npos);
}

TEST(CameraSelection, SaysWhatItNeeds) {
  try {
    ResolveCameraFile("/data/my_robot_run", "", nullptr);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("my_robot_run"), std::string::npos) << what;
    EXPECT_NE(what.find("--camera"), std::string::npos) << what;
  }
  EXPECT_THROW(ResolveCameraFile("/data/x", "no_such_camera", nullptr), ConfigError);
}

}  // namespace
}  // namespace mmvo
