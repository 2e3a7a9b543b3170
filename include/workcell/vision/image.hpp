#pragma once
// Binary images with bit-packed rows (bit x % 64 of word x / 64 of a row; 1 = part), grey images
// read from PGM or PNG files, thresholding, and writing PGM.
//
// Image coordinates: column x left to right, row y top to bottom, origin at the top-left corner of
// the top-left pixel; pixel (x, y) covers [x, x+1) × [y, y+1).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace workcell::vision {

class BinaryImage {
 public:
  BinaryImage() = default;
  BinaryImage(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  int words_per_row() const { return words_; }
  const std::uint64_t* row(int y) const { return bits_.data() + static_cast<std::size_t>(y) * words_; }
  std::uint64_t* row(int y) { return bits_.data() + static_cast<std::size_t>(y) * words_; }

  bool get(int x, int y) const { return (row(y)[x >> 6] >> (x & 63)) & 1u; }
  void set(int x, int y, bool part) {
    const std::uint64_t bit = std::uint64_t{1} << (x & 63);
    if (part)
      row(y)[x >> 6] |= bit;
    else
      row(y)[x >> 6] &= ~bit;
  }
  // Number of part pixels in rows [y0, y1).
  int count(int y0, int y1) const;
  // Appends the rows of another image of the same width below this one (frame concatenation).
  void append(const BinaryImage& below);

  bool operator==(const BinaryImage& other) const = default;

 private:
  int width_ = 0;
  int height_ = 0;
  int words_ = 0;
  std::vector<std::uint64_t> bits_;  // bits beyond the width are always zero
};

struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major
};

// The largest image read_grey_image decodes: a camera's frames, not a poster (docs/vision.md).
constexpr std::int64_t kMaxImageSide = 16384;                    // pixels, each side
constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;  // 67 Mpx in all

// Reads a PGM (P5 or P2, any maxval up to 65535, scaled to 0 … 255) or PNG file as 8-bit grey
// (colour is converted). The size in the header is checked before anything is decoded. Throws
// std::invalid_argument naming the file when it cannot be read or its size is not a camera's.
GreyImage read_grey_image(const std::filesystem::path& file);

// A pixel is part when its value is below the threshold (dark part on a bright belt), or at or
// above it when part_is_bright.
BinaryImage threshold(const GreyImage& image, int threshold, bool part_is_bright);

// Writes a binary PGM (P5): part pixels black (0), others white (255).
void write_pgm(const BinaryImage& image, const std::filesystem::path& file);

}  // namespace workcell::vision
