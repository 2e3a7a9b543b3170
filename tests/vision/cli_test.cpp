// The built `workcell vision` commands: render a part, analyse the image, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"

namespace {

using VisionCli = workcell::test::CliTest;

TEST_F(VisionCli, RenderThenAnalyseFindsThePartWhereItWasPut) {
  const auto image = dir_ / "l.pgm";
  const auto rendered = run("vision render l-bracket --x-mm -30 --y-mm 20 --theta-deg 30 --out " + image.string());
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  const auto r = nlohmann::json::parse(rendered.out);
  EXPECT_EQ(r["frames"], 3);
  ASSERT_EQ(r["parts"].size(), 1u);
  EXPECT_EQ(r["parts"][0]["identity"], "l-bracket");
  EXPECT_NEAR(r["parts"][0]["along_mm"].get<double>(), -30, 0.5);
  EXPECT_NEAR(r["parts"][0]["lateral_mm"].get<double>(), 20, 0.5);
  EXPECT_NEAR(r["parts"][0]["theta_deg"].get<double>(), 30, 1);
  ASSERT_TRUE(std::filesystem::exists(image));

  for (const std::string method : {"fit", "lut"}) {
    const auto analysed = run("vision analyze " + image.string() + " --mm-per-px 2.0703125,0.71875 --method " + method);
    ASSERT_EQ(analysed.status, 0) << analysed.err;
    const auto a = nlohmann::json::parse(analysed.out);
    ASSERT_EQ(a["parts"].size(), 1u);
    EXPECT_TRUE(a["refusals"].empty());
    const auto& part = a["parts"][0];
    EXPECT_EQ(part["identity"], "l-bracket");
    EXPECT_GT(part["confidence"].get<double>(), 0.9);
    EXPECT_EQ(part["symmetry_deg"].get<double>(), 360);
    // The same silhouette as the station saw, in image coordinates.
    const auto& seen = r["parts"][0]["image"];
    EXPECT_DOUBLE_EQ(part["image_centroid_mm"][0].get<double>(), seen["image_centroid_mm"][0].get<double>());
    EXPECT_DOUBLE_EQ(part["image_centroid_mm"][1].get<double>(), seen["image_centroid_mm"][1].get<double>());
    EXPECT_DOUBLE_EQ(part["area_mm2"].get<double>(), seen["area_mm2"].get<double>());
    // Issue 16: the angle rendered comes back in the cell frame, within the method's accuracy; in the
    // image frame it is −90° − 30° ≡ 240°.
    const double accuracy = method == "fit" ? 1.0 : 6.0;
    EXPECT_NEAR(part["theta_deg"].get<double>(), 30, accuracy);
    EXPECT_NEAR(part["image_theta_deg"].get<double>(), 240, accuracy);
  }
}

TEST_F(VisionCli, RefusalsAreReported) {
  const auto image = dir_ / "edge.pgm";
  ASSERT_EQ(run("vision render rectangle --x-mm -30 --y-mm 125 --theta-deg 0 --out " + image.string()).status, 0);
  const auto analysed = run("vision analyze " + image.string() + " --mm-per-px 2.0703125,0.71875");
  ASSERT_EQ(analysed.status, 0) << analysed.err;
  const auto a = nlohmann::json::parse(analysed.out);
  EXPECT_TRUE(a["parts"].empty());
  ASSERT_EQ(a["refusals"].size(), 1u);
  EXPECT_EQ(a["refusals"][0]["reason"], "touches_window_edge");
}

TEST_F(VisionCli, BadInputIsNamedAndFails) {
  const auto missing = run("vision analyze /nonexistent/frame.png --mm-per-px 2,0.7");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("/nonexistent/frame.png"), std::string::npos) << missing.err;

  // The scale and the parts library are checked before the image is read.
  const std::string image = "/nonexistent/any.pgm";
  const auto scale = run("vision analyze " + image + " --mm-per-px 2");
  EXPECT_NE(scale.status, 0);
  EXPECT_NE(scale.err.find("--mm-per-px"), std::string::npos) << scale.err;
  for (const char* size : {"inf,1", "nan,1", "0,1", "2,1e308", "2,-1"}) {
    const auto bad = run("vision analyze " + image + " --mm-per-px " + size);
    EXPECT_NE(bad.status, 0) << size;
    EXPECT_NE(bad.err.find("--mm-per-px: expected two numbers X,Y in [0.001, 1000]"), std::string::npos) << bad.err;
  }
  const auto part = run("vision render sprocket --x-mm 0 --y-mm 0 --theta-deg 0 --out " + (dir_ / "x.pgm").string());
  EXPECT_NE(part.status, 0);
  EXPECT_NE(part.err.find("sprocket"), std::string::npos) << part.err;
  const auto library = dir_ / "parts.toml";
  std::ofstream(library)
      << "[[part]]\nname = \"x\"\nsymmetry_deg = 7\nthickness_mm = 1\n[[part.outline]]\ncircle_mm = [0, 0, 5]\n";
  const auto parts = run("vision analyze " + image + " --mm-per-px 2,0.7 --parts " + library.string());
  EXPECT_NE(parts.status, 0);
  EXPECT_NE(parts.err.find(library.string()), std::string::npos) << parts.err;
  EXPECT_NE(parts.err.find("symmetry"), std::string::npos) << parts.err;
}

}  // namespace
