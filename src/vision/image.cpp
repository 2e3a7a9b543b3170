#include "workcell/vision/image.hpp"

#include <fmt/core.h>
#include <png.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

namespace workcell::vision {

BinaryImage::BinaryImage(int width, int height) : width_(width), height_(height), words_((width + 63) / 64) {
  if (width <= 0 || height < 0) throw std::invalid_argument(fmt::format("bad image size {} x {}", width, height));
  bits_.assign(static_cast<std::size_t>(words_) * static_cast<std::size_t>(height), 0);
}

int BinaryImage::count(int y0, int y1) const {
  int n = 0;
  for (auto it = bits_.begin() + static_cast<std::ptrdiff_t>(y0) * words_;
       it != bits_.begin() + static_cast<std::ptrdiff_t>(y1) * words_; ++it)
    n += std::popcount(*it);
  return n;
}

void BinaryImage::append(const BinaryImage& below) {
  if (height_ == 0 && width_ == 0) {
    *this = below;
    return;
  }
  if (below.width_ != width_)
    throw std::invalid_argument(
        fmt::format("cannot stack a {}-pixel-wide frame below a {}-pixel-wide image", below.width_, width_));
  bits_.insert(bits_.end(), below.bits_.begin(), below.bits_.end());
  height_ += below.height_;
}

namespace {

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", file.string(), why));
}

// Checked before any pixel is decoded, so a header that lies costs nothing (docs/vision.md).
void check_size(const std::filesystem::path& file, std::int64_t width, std::int64_t height) {
  if (width >= 1 && height >= 1 && width <= kMaxImageSide && height <= kMaxImageSide &&
      width * height <= kMaxImagePixels)
    return;
  refuse(file, fmt::format("the header claims {} x {} pixels; a camera image is 1 to {} pixels a side and at most {} "
                           "pixels in all",
                           width, height, kMaxImageSide, kMaxImagePixels));
}

// A PGM header's next number, past whitespace and # comments; -1 when there is none.
std::int64_t pgm_number(std::istream& in) {
  int c = in.get();
  for (;;) {
    if (c == '#') {
      while (c != EOF && c != '\n' && c != '\r') c = in.get();
    } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
      c = in.get();
    } else {
      break;
    }
  }
  if (c < '0' || c > '9') return -1;
  std::int64_t v = 0;
  for (int digits = 0; c >= '0' && c <= '9'; c = in.get())
    if (++digits <= 12) v = v * 10 + (c - '0');  // more digits: too large anyway
  if (c != EOF) in.unget();
  return v;
}

// Netpbm's grey map, binary (P5) or plain (P2), 8 or 16 bits: samples scaled from [0, maxval] to
// [0, 255].
GreyImage read_pgm(const std::filesystem::path& file, std::istream& in, bool plain) {
  const std::int64_t width = pgm_number(in), height = pgm_number(in), maxval = pgm_number(in);
  if (width < 0 || height < 0 || maxval < 0) refuse(file, "not a PGM image: its header lacks width, height or maxval");
  check_size(file, width, height);
  if (maxval < 1 || maxval > 65535) refuse(file, fmt::format("PGM maxval {} is not in [1, 65535]", maxval));
  GreyImage g;
  g.width = static_cast<int>(width);
  g.height = static_cast<int>(height);
  const auto n = static_cast<std::size_t>(width * height);
  g.pixels.resize(n);
  const auto scaled = [&](std::int64_t v) {
    if (v > maxval) refuse(file, fmt::format("a pixel value {} is above the PGM maxval {}", v, maxval));
    return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
  };
  if (plain) {
    for (auto& px : g.pixels) {
      const auto v = pgm_number(in);
      if (v < 0) refuse(file, fmt::format("the PGM image ends before its {} x {} pixels", width, height));
      px = scaled(v);
    }
    return g;
  }
  in.get();  // the single whitespace after maxval
  const std::size_t bytes = maxval < 256 ? 1 : 2;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  const auto at = in.tellg();
  if (ec || at < 0 || size < static_cast<std::uintmax_t>(at) + n * bytes)
    refuse(file, fmt::format("the PGM image ends before its {} x {} pixels", width, height));
  std::vector<unsigned char> data(n * bytes);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(in.gcount()) != data.size())
    refuse(file, fmt::format("the PGM image ends before its {} x {} pixels", width, height));
  for (std::size_t i = 0; i < n; ++i)
    g.pixels[i] = scaled(bytes == 1 ? data[i] : (std::int64_t{data[2 * i]} << 8) | data[2 * i + 1]);
  return g;
}

// What decode_png fills: trivially destructible, since libpng's errors longjmp over its frame.
struct PngRead {
  std::uint8_t** rows;  // height rows of width bytes, the size of the IHDR checked
  int width;
  int height;
  char error[160];
};

void png_failed(png_structp png, png_const_charp message) {
  auto* read = static_cast<PngRead*>(png_get_error_ptr(png));
  std::snprintf(read->error, sizeof read->error, "%s", message);
  png_longjmp(png, 1);
}

void png_warned(png_structp, png_const_charp) {}  // an odd ancillary chunk is no reason to print

// The 8-bit grey image OpenCV's imread(IMREAD_GRAYSCALE) gave before, by the same libpng
// transforms: 16 bits stripped to 8, alpha dropped, palettes and 1, 2, 4-bit grey expanded, colour
// weighted 0.299 R + 0.587 G + 0.114 B. Only C objects live here, for the longjmp.
bool decode_png(const char* path, PngRead& read) {
  std::FILE* const in = std::fopen(path, "rb");
  if (in == nullptr) {
    std::snprintf(read.error, sizeof read.error, "%s", std::strerror(errno));
    return false;
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &read, png_failed, png_warned);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  bool ok = false;
  if (info == nullptr) {
    std::snprintf(read.error, sizeof read.error, "out of memory");
  } else if (setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, in);
    png_read_info(png, info);
    const int colour = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
    if (depth == 16) png_set_strip_16(png);
    png_set_strip_alpha(png);
    if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if ((colour & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if ((colour & PNG_COLOR_MASK_COLOR) != 0) png_set_rgb_to_gray(png, 1, 0.299, 0.587);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_channels(png, info) != 1 || png_get_rowbytes(png, info) != static_cast<png_size_t>(read.width) ||
        png_get_image_height(png, info) != static_cast<png_uint_32>(read.height))
      png_error(png, "unexpected pixel layout after conversion to 8-bit grey");
    png_read_image(png, read.rows);
    png_read_end(png, nullptr);
    ok = true;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(in);
  return ok;
}

}  // namespace

GreyImage read_grey_image(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::invalid_argument(fmt::format("{}: no such image file", file.string()));
  std::ifstream in(file, std::ios::binary);
  unsigned char magic[24] = {};
  in.read(reinterpret_cast<char*>(magic), 2);
  if (in.gcount() == 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '2'))
    return read_pgm(file, in, magic[1] == '2');
  // PNG: the signature, then the IHDR chunk with the width and height (big-endian).
  in.read(reinterpret_cast<char*>(magic) + 2, sizeof(magic) - 2);
  constexpr unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != sizeof(magic) - 2 || !std::equal(std::begin(kPng), std::end(kPng), magic) ||
      std::string_view(reinterpret_cast<const char*>(magic) + 12, 4) != "IHDR")
    refuse(file, "not a PGM (P5, P2) or PNG image");
  const auto be32 = [&](int at) {
    return (std::int64_t{magic[at]} << 24) | (std::int64_t{magic[at + 1]} << 16) | (std::int64_t{magic[at + 2]} << 8) |
           magic[at + 3];
  };
  check_size(file, be32(16), be32(20));
  GreyImage g;
  g.width = static_cast<int>(be32(16));
  g.height = static_cast<int>(be32(20));
  g.pixels.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  std::vector<std::uint8_t*> rows(static_cast<std::size_t>(g.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = g.pixels.data() + y * static_cast<std::size_t>(g.width);
  PngRead read{rows.data(), g.width, g.height, {}};
  if (!decode_png(file.c_str(), read)) refuse(file, fmt::format("not a readable PNG image ({})", read.error));
  return g;
}

BinaryImage threshold(const GreyImage& image, int threshold, bool part_is_bright) {
  BinaryImage out(image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int v = image.pixels[static_cast<std::size_t>(y) * image.width + x];
      if ((v < threshold) != part_is_bright) out.set(x, y, true);
    }
  return out;
}

void write_pgm(const BinaryImage& image, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::invalid_argument(fmt::format("{}: cannot open for writing", file.string()));
  out << "P5\n" << image.width() << ' ' << image.height() << "\n255\n";
  std::vector<char> line(static_cast<std::size_t>(image.width()));
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) line[x] = image.get(x, y) ? '\0' : '\xff';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  if (!out) throw std::invalid_argument(fmt::format("{}: write failed", file.string()));
}

}  // namespace workcell::vision
