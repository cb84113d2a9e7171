// Bad images: the loaders' messages, and how a reader reports them (kCorrupt, then the next frame).
#include "io/image_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "io/sequence_fixture.h"
#include "mmvo/io/tum_dataset.h"

namespace mmvo {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The TUM fixture: frames 0..3 are colour 10.000, 10.033, 10.100, 10.133 with depth 10.005, 10.035,
// 10.095, 10.131.
struct Fixture {
  std::string dir;
  std::string Color(double t) const { return dir + "/rgb/" + test::StampName(t) + ".png"; }
  std::string Depth(double t) const { return dir + "/depth/" + test::StampName(t) + ".png"; }
};

Fixture MakeFixture(const std::string& tag) {
  Fixture f{test::MakeTempDir(tag)};
  test::WriteTumSequence(f.dir, test::TumColorStamps(), test::TumDepthStamps());
  return f;
}

// Reads all frames; returns the statuses and fills `errors` (one per frame, "" for kOk).
std::vector<ReadStatus> ReadAll(const std::string& dir, std::vector<std::string>* errors,
                                std::vector<RgbdFrame>* frames = nullptr) {
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  std::vector<ReadStatus> out;
  for (;;) {
    RgbdFrame f;
    const ReadResult r = reader->Next(&f);
    if (r.status == ReadStatus::kEnd) break;
    out.push_back(r.status);
    errors->push_back(r.error);
    if (frames) frames->push_back(f);
  }
  return out;
}

const std::vector<ReadStatus> kSecondCorrupt{ReadStatus::kOk, ReadStatus::kCorrupt, ReadStatus::kOk, ReadStatus::kOk};

TEST(ImageFile, TruncatedColourPngIsCorruptAndReaderGoesOn) {
  const Fixture fx = MakeFixture("img-trunc");
  test::TruncateToHalf(fx.Color(10.033));
  std::vector<std::string> errors;
  std::vector<RgbdFrame> frames;
  EXPECT_EQ(ReadAll(fx.dir, &errors, &frames), kSecondCorrupt);
  EXPECT_EQ(errors[1].rfind("frame 1: colour image " + fx.Color(10.033) + " is truncated", 0), 0u) << errors[1];
  EXPECT_TRUE(Contains(errors[1], "ends before IEND")) << errors[1];
  EXPECT_TRUE(frames[1].color.empty());
  EXPECT_EQ(frames[2].index, 2);
  EXPECT_NEAR(frames[2].timestamp_s, 10.100, 1e-9);
  EXPECT_EQ(frames[2].color.type(), CV_8UC3);
}

TEST(ImageFile, TruncatedDepthPngIsCorrupt) {
  const Fixture fx = MakeFixture("img-trunc-d");
  test::TruncateToHalf(fx.Depth(10.035));
  std::vector<std::string> errors;
  EXPECT_EQ(ReadAll(fx.dir, &errors), kSecondCorrupt);
  EXPECT_TRUE(Contains(errors[1], "depth image " + fx.Depth(10.035) + " is truncated")) << errors[1];
}

TEST(ImageFile, EightBitDepthIsCorrupt) {
  const Fixture fx = MakeFixture("img-d8");
  test::WriteImage(fx.Depth(10.035), cv::Mat(test::kHeight, test::kWidth, CV_8UC1, cv::Scalar(7)));
  std::vector<std::string> errors;
  EXPECT_EQ(ReadAll(fx.dir, &errors), kSecondCorrupt);
  EXPECT_TRUE(Contains(errors[1], "depth image " + fx.Depth(10.035) + " is not 16-bit single-channel (found 8UC1)"))
      << errors[1];
}

TEST(ImageFile, SizeMismatchNamesBothSizes) {
  const Fixture fx = MakeFixture("img-size");
  test::WriteImage(fx.Depth(10.035), test::TestDepth(1000, 32, 24));
  std::vector<std::string> errors;
  EXPECT_EQ(ReadAll(fx.dir, &errors), kSecondCorrupt);
  EXPECT_TRUE(Contains(
      errors[1], "colour image " + fx.Color(10.033) + " is 64x48 but depth image " + fx.Depth(10.035) + " is 32x24"))
      << errors[1];
}

TEST(ImageFile, MissingEmptyAndGarbageFilesAreCorrupt) {
  const Fixture fx = MakeFixture("img-missing");
  std::filesystem::remove(fx.Depth(10.035));
  test::WriteFile(fx.Color(10.100), "");
  test::WriteFile(fx.Color(10.133), "this is not an image");
  std::vector<std::string> errors;
  const std::vector<ReadStatus> expected{ReadStatus::kOk, ReadStatus::kCorrupt, ReadStatus::kCorrupt,
                                         ReadStatus::kCorrupt};
  EXPECT_EQ(ReadAll(fx.dir, &errors), expected);
  EXPECT_TRUE(Contains(errors[1], "depth image " + fx.Depth(10.035) + " is missing")) << errors[1];
  EXPECT_TRUE(Contains(errors[2], "colour image " + fx.Color(10.100) + " is empty (0 bytes)")) << errors[2];
  EXPECT_TRUE(Contains(errors[3], "colour image " + fx.Color(10.133) + " cannot be decoded")) << errors[3];
}

// Neither PNG nor JPEG: refused before OpenCV picks a decoder (a DICOM-looking file once aborted the
// process inside GDCM: tests/fuzz/regressions/png/dicom_gdcm_assert.bin).
TEST(ImageFile, OtherFormatsAreRefusedBeforeDecoding) {
  const Fixture fx = MakeFixture("img-other");
  std::string dicom(132, '\0');
  dicom.replace(128, 4, "DICM");
  test::WriteFile(fx.Color(10.133), dicom);
  std::vector<std::string> errors;
  const std::vector<ReadStatus> expected{ReadStatus::kOk, ReadStatus::kOk, ReadStatus::kOk, ReadStatus::kCorrupt};
  EXPECT_EQ(ReadAll(fx.dir, &errors), expected);
  EXPECT_TRUE(Contains(errors[3], "colour image " + fx.Color(10.133) +
                                      " cannot be decoded (not a PNG or JPEG file: it starts with bytes 00 00 00 00)"))
      << errors[3];
}

TEST(ImageFile, SixteenBitColourIsCorrupt) {
  const Fixture fx = MakeFixture("img-c16");
  test::WriteImage(fx.Color(10.033), cv::Mat(test::kHeight, test::kWidth, CV_16UC3, cv::Scalar(1, 2, 3)));
  std::vector<std::string> errors;
  EXPECT_EQ(ReadAll(fx.dir, &errors), kSecondCorrupt);
  EXPECT_TRUE(Contains(errors[1], "colour image " + fx.Color(10.033) + " is not 8-bit (found 16UC3)")) << errors[1];
}

TEST(ImageFile, GrayColourIsConvertedToBgr) {
  const Fixture fx = MakeFixture("img-gray");
  test::WriteImage(fx.Color(10.033), cv::Mat(test::kHeight, test::kWidth, CV_8UC1, cv::Scalar(77)));
  std::vector<std::string> errors;
  std::vector<RgbdFrame> frames;
  const std::vector<ReadStatus> all_ok(4, ReadStatus::kOk);
  EXPECT_EQ(ReadAll(fx.dir, &errors, &frames), all_ok);
  EXPECT_EQ(frames[1].color.type(), CV_8UC3);
  EXPECT_EQ(frames[1].color.at<cv::Vec3b>(5, 5), cv::Vec3b(77, 77, 77));
}

TEST(ImageFile, PngWithoutIendIsTruncated) {
  const std::string dir = test::MakeTempDir("img-iend");
  const std::string path = dir + "/x.png";
  test::WriteImage(path, test::TestColor(3));
  cv::Mat img;
  ASSERT_EQ(DecodeImageFile(path, &img), "");
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, test::kWidth);

  // Drop only the 12-byte IEND chunk: the pixel data is all there, the file is still cut short.
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 12);
  const std::string e = DecodeImageFile(path, &img);
  EXPECT_EQ(e, "image " + path + " is truncated (" + std::to_string(size - 12) +
                   " bytes, PNG chunk stream ends before IEND)");
  EXPECT_TRUE(img.empty());
}

// An "image bomb": a valid PNG whose header declares 20000x20000 pixels is refused before its
// decoder allocates 1.2 GB; so is a JPEG frame header, and the bound is an option.
TEST(ImageFile, AHeaderDeclaringTooManyPixelsIsRefusedBeforeDecoding) {
  const std::string dir = test::MakeTempDir("img-bomb");
  const std::string path = dir + "/x.png";
  test::WriteImage(path, test::TestColor(3));
  std::string bytes = test::ReadFile(path);
  for (int k = 0; k < 2; ++k) {  // IHDR width and height (big-endian 20000), CRC left wrong
    bytes[16 + 4 * k] = 0;
    bytes[17 + 4 * k] = 0;
    bytes[18 + 4 * k] = static_cast<char>(0x4E);
    bytes[19 + 4 * k] = static_cast<char>(0x20);
  }
  test::WriteFile(path, bytes);
  cv::Mat img;
  const std::string e = DecodeImageFile(path, &img);
  EXPECT_NE(e.find("declares 20000x20000 pixels, more than dataset.max_image_pixels"), std::string::npos) << e;
  EXPECT_TRUE(img.empty());
  const std::string jpeg = dir + "/x.jpg";
  cv::imwrite(jpeg, test::TestColor(3));
  EXPECT_EQ(DecodeImageFile(jpeg, &img), "");
  EXPECT_NE(DecodeImageFile(jpeg, &img, 100).find("more than dataset.max_image_pixels (100)"), std::string::npos);
}

TEST(ImageFile, AnImagePathThatIsADirectoryOrDeviceSaysSo) {
  const std::string dir = test::MakeTempDir("img-dir");
  cv::Mat img;
  EXPECT_NE(DecodeImageFile(dir, &img).find("is a directory"), std::string::npos);
  EXPECT_NE(DecodeImageFile("/dev/zero", &img).find("character device"), std::string::npos);
}

}  // namespace
}  // namespace mmvo
