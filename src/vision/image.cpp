#include "workcell/vision/image.hpp"

#include <fmt/core.h>

#include <bit>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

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

GreyImage read_grey_image(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::invalid_argument(fmt::format("{}: no such image file", file.string()));
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::invalid_argument(fmt::format("{}: not a readable PGM or PNG image", file.string()));
  GreyImage g;
  g.width = m.cols;
  g.height = m.rows;
  g.pixels.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) g.pixels[static_cast<std::size_t>(y) * m.cols + x] = m.at<std::uint8_t>(y, x);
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
