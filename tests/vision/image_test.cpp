// Bit-packed binary images, reading PGM and PNG, thresholding, writing PGM.
#include <gtest/gtest.h>

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "workcell/vision/image.hpp"

namespace workcell::vision {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("workcell_vision_" + std::to_string(::getpid()) + "_" + name);
}

TEST(Image, BitsAcrossWordBoundaries) {
  BinaryImage image(130, 3);
  EXPECT_EQ(image.words_per_row(), 3);
  for (int x : {0, 63, 64, 127, 128, 129}) image.set(x, 1, true);
  EXPECT_EQ(image.count(0, 3), 6);
  EXPECT_EQ(image.count(1, 2), 6);
  EXPECT_TRUE(image.get(64, 1));
  EXPECT_FALSE(image.get(65, 1));
  image.set(64, 1, false);
  EXPECT_EQ(image.count(0, 3), 5);
  BinaryImage below(130, 2);
  below.set(5, 1, true);
  image.append(below);
  EXPECT_EQ(image.height(), 5);
  EXPECT_TRUE(image.get(5, 4));
  EXPECT_THROW(image.append(BinaryImage(64, 1)), std::invalid_argument);
}

TEST(Image, WrittenPgmReadsBackAsTheSameImage) {
  BinaryImage image(77, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 77; ++x) image.set(x, y, (x * 7 + y * 3) % 5 == 0);
  const auto file = temp("roundtrip.pgm");
  write_pgm(image, file);
  const GreyImage grey = read_grey_image(file);
  EXPECT_EQ(grey.width, 77);
  EXPECT_EQ(grey.height, 20);
  EXPECT_EQ(threshold(grey, 128, false), image);
  std::filesystem::remove(file);
}

TEST(Image, GreyPngWithThresholdAndPolarity) {
  cv::Mat m(10, 12, CV_8U, cv::Scalar(200));
  m.at<std::uint8_t>(2, 3) = 40;   // dark
  m.at<std::uint8_t>(4, 5) = 127;  // just below the threshold
  m.at<std::uint8_t>(6, 7) = 128;  // at it: not part
  const auto file = temp("grey.png");
  ASSERT_TRUE(cv::imwrite(file.string(), m));
  const GreyImage grey = read_grey_image(file);
  const BinaryImage dark = threshold(grey, 128, false);
  EXPECT_EQ(dark.count(0, 10), 2);
  EXPECT_TRUE(dark.get(3, 2));
  EXPECT_TRUE(dark.get(5, 4));
  EXPECT_FALSE(dark.get(7, 6));
  const BinaryImage bright = threshold(grey, 128, true);
  EXPECT_EQ(bright.count(0, 10), 120 - 2);
  std::filesystem::remove(file);
}

// A PNG of any colour type, depth and interlacing, its samples from a fixed sequence; palettes have
// 2^depth colours. With `transparency`, a tRNS chunk: the first palette entries, or one grey or
// colour (types with an alpha channel have none). libpng's own error handling
// (an abort) is enough for a test's writer.
void write_png(const std::filesystem::path& file, int colour, int depth, bool interlaced, bool transparency) {
  constexpr int kWidth = 37, kHeight = 11;
  std::FILE* out = std::fopen(file.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, out);
  png_set_IHDR(png, info, kWidth, kHeight, depth, colour, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::uint32_t state = 12345;
  const auto next = [&] { return static_cast<png_byte>((state = state * 1664525u + 1013904223u) >> 24); };
  std::vector<png_color> palette(std::size_t{1} << depth);
  std::vector<png_byte> alpha(std::min<std::size_t>(4, palette.size()));
  png_color_16 key{0, 1, 1, 1, 1};  // the transparent grey or colour
  if (colour == PNG_COLOR_TYPE_PALETTE) {
    for (auto& c : palette) c = {next(), next(), next()};
    png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
    for (auto& a : alpha) a = next();
    if (transparency) png_set_tRNS(png, info, alpha.data(), static_cast<int>(alpha.size()), nullptr);
  } else if (transparency && (colour & PNG_COLOR_MASK_ALPHA) == 0) {
    png_set_tRNS(png, info, nullptr, 1, &key);
  }
  png_write_info(png, info);
  std::vector<png_byte> image(png_get_rowbytes(png, info) * kHeight);
  for (auto& b : image) b = next();
  std::vector<png_bytep> rows(kHeight);
  for (int y = 0; y < kHeight; ++y) rows[y] = image.data() + y * png_get_rowbytes(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(out);
}

// The PNG reader gives what OpenCV's imread(IMREAD_GRAYSCALE), which it replaced, gives: every
// colour type and depth, interlaced or not, with and without transparency.
TEST(Image, PngReadsAsOpenCvDid) {
  struct Kind {
    int colour;
    std::vector<int> depths;
  };
  const std::vector<Kind> kinds{{PNG_COLOR_TYPE_GRAY, {1, 2, 4, 8, 16}},
                                {PNG_COLOR_TYPE_GRAY_ALPHA, {8, 16}},
                                {PNG_COLOR_TYPE_RGB, {8, 16}},
                                {PNG_COLOR_TYPE_RGB_ALPHA, {8, 16}},
                                {PNG_COLOR_TYPE_PALETTE, {1, 2, 4, 8}}};
  const auto file = temp("kinds.png");
  for (const auto& kind : kinds)
    for (int depth : kind.depths)
      for (bool interlaced : {false, true})
        for (bool transparency : {false, true}) {
          SCOPED_TRACE(testing::Message() << "colour type " << kind.colour << ", " << depth << " bits"
                                          << (interlaced ? ", interlaced" : "") << (transparency ? ", tRNS" : ""));
          write_png(file, kind.colour, depth, interlaced, transparency);
          const cv::Mat oracle = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
          ASSERT_FALSE(oracle.empty());
          const GreyImage grey = read_grey_image(file);
          ASSERT_EQ(grey.width, oracle.cols);
          ASSERT_EQ(grey.height, oracle.rows);
          EXPECT_EQ(grey.pixels, std::vector<std::uint8_t>(oracle.datastart, oracle.dataend));
        }
  std::filesystem::remove(file);
}

TEST(Image, UnreadableFilesAreNamed) {
  const auto missing = temp("missing.pgm");
  try {
    read_grey_image(missing);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
  }
  const auto junk = temp("junk.png");
  std::ofstream(junk) << "not an image";
  EXPECT_THROW(read_grey_image(junk), std::invalid_argument);
  std::filesystem::remove(junk);
}

// A file with exactly these bytes.
std::filesystem::path write_bytes(const std::string& name, const std::string& bytes) {
  const auto file = temp(name);
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

// The message read_grey_image refuses `file` with, or "" when it reads it.
std::string refusal(const std::filesystem::path& file) {
  try {
    read_grey_image(file);
    return {};
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

TEST(Image, PgmMaxvalIsHonoured) {
  // Issue 15: maxval 100 and 1000 files were read as if their maxval were 255.
  const auto eight =
      write_bytes("maxval100.pgm", std::string("P5\n# a comment\n4 1\n100\n") + '\0' + '\x32' + '\x3c' + 'd');
  const GreyImage a = read_grey_image(eight);
  EXPECT_EQ(a.pixels, (std::vector<std::uint8_t>{0, 128, 153, 255}));  // 0, 50, 60, 100 of 100
  EXPECT_EQ(threshold(a, 128, false).count(0, 1), 1);                  // 60 % grey is belt, not part
  std::string wide = "P5 3 1 1000\n";
  for (int v : {0, 500, 1000}) wide += {static_cast<char>(v >> 8), static_cast<char>(v & 0xff)};
  const auto sixteen = write_bytes("maxval1000.pgm", wide);
  EXPECT_EQ(read_grey_image(sixteen).pixels, (std::vector<std::uint8_t>{0, 128, 255}));
  const auto plain = write_bytes("plain.pgm", "P2\n3 1\n15\n0 5 15\n");
  EXPECT_EQ(read_grey_image(plain).pixels, (std::vector<std::uint8_t>{0, 85, 255}));
  const auto over = write_bytes("over.pgm", "P2 2 1 10 3 11\n");
  EXPECT_EQ(refusal(over), over.string() + ": a pixel value 11 is above the PGM maxval 10");
  const auto zero = write_bytes("zero.pgm", "P2 1 1 0 0\n");
  EXPECT_EQ(refusal(zero), zero.string() + ": PGM maxval 0 is not in [1, 65535]");
  for (const auto& f : {eight, sixteen, plain, over, zero}) std::filesystem::remove(f);
}

TEST(Image, HeaderSizesAreCheckedBeforeDecoding) {
  // A PGM claiming 100000 × 100000 pixels (an OpenCV assertion before) and a PNG claiming
  // 32000 × 32000 (2 GB decoded before): refused from the header, naming the file.
  const auto pgm = write_bytes("huge.pgm", "P5\n100000 100000\n255\n" + std::string(16, '\0'));
  EXPECT_EQ(refusal(pgm), pgm.string() +
                              ": the header claims 100000 x 100000 pixels; a camera image is 1 to 16384 pixels a side "
                              "and at most 67108864 pixels in all");
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x7d\0\0\0\x7d\0", 8);  // 32000, 32000
  png += std::string("\x08\0\0\0\0", 5) + std::string(64, 'x');
  const auto big = write_bytes("huge.png", png);
  EXPECT_EQ(refusal(big), big.string() +
                              ": the header claims 32000 x 32000 pixels; a camera image is 1 to 16384 pixels a side "
                              "and at most 67108864 pixels in all");
  const auto empty = write_bytes("empty.pgm", "P5 0 5 255\n");
  EXPECT_NE(refusal(empty).find("claims 0 x 5 pixels"), std::string::npos) << refusal(empty);
  // A header that promises more pixels than the file holds.
  const auto short_file = write_bytes("short.pgm", "P5 10 10 255\n" + std::string(99, 'x'));
  EXPECT_EQ(refusal(short_file), short_file.string() + ": the PGM image ends before its 10 x 10 pixels");
  const auto bmp = write_bytes("picture.bmp", "BM" + std::string(100, '\0'));
  EXPECT_EQ(refusal(bmp), bmp.string() + ": not a PGM (P5, P2) or PNG image");
  for (const auto& f : {pgm, big, empty, short_file, bmp}) std::filesystem::remove(f);
}

}  // namespace
}  // namespace workcell::vision
