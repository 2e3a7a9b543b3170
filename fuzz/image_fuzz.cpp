// libFuzzer target for the image decoders of `workcell vision analyze` (scripts/fuzz image): PGM
// (P5, P2) and PNG. Any file must be refused with std::invalid_argument naming it, or decode to an
// image of the size its header gives, which thresholds: no crash, no other exception, no undefined
// behaviour (ASan, UBSan), and no allocation beyond libFuzzer's limit for a header that lies.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "workcell/vision/image.hpp"

namespace {

// The decoders read files: each input is written to this process's own one.
const std::string& input_file() {
  static const std::string file = "/tmp/workcell-image-fuzz-" + std::to_string(::getpid());
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(input_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto image = workcell::vision::read_grey_image(input_file());
    if (image.width < 1 || image.height < 1 ||
        image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
      __builtin_trap();
    const auto binary = workcell::vision::threshold(image, 128, false);
    if (binary.width() != image.width || binary.height() != image.height) __builtin_trap();
  } catch (const std::invalid_argument&) {
    // Refused, as it should be.
  }
  return 0;
}
