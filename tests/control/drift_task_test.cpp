// The drift task's sequence without a plant: aim once synchronised, take one frame when settled,
// then hand the path task the measured drift (or nothing, when measuring only or refused).
#include "workcell/control/drift_task.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "workcell/vision/parts.hpp"

using namespace workcell;
using namespace workcell::control;

namespace {

constexpr double kTau = 0.0288;

// A wrist camera over a rectangle that drifted by (3, −2) mm and 2° from where the primary image
// saw it, the rendering done here as the plant would.
class ScriptedWristCamera final : public plant::WristCameraPort {
 public:
  ScriptedWristCamera(const vision::WristCameraConfig& config, const vision::Part& part)
      : camera_(config), part_(part) {}
  plant::WristFrame take_frame() override {
    ++frames;
    plant::WristFrame f;
    f.taken = true;
    f.effector = {effector_mm, effector_theta};
    if (blind) return f;  // nothing in the image
    camera_.take(part_, truth, f.effector, 1);
    f.boundary = camera_.boundary_points(f.effector);
    return f;
  }
  vision::PlanePose truth;
  vision::Vec2 effector_mm = vision::Vec2::Zero();
  double effector_theta = 0.3;  // rad: the path task turned the wrist to the part's θ
  bool blind = false;
  int frames = 0;

 private:
  vision::WristCamera camera_;
  const vision::Part& part_;
};

struct Bench {
  std::shared_ptr<const vision::PartsLibrary> parts =
      std::make_shared<const vision::PartsLibrary>(vision::PartsLibrary::load(vision::PartsLibrary::default_file()));
  DriftCorrectionConfig config = [this] {
    DriftCorrectionConfig c;
    c.parts = parts;
    c.part = "rectangle";
    c.measure_after = 0.5;
    c.settle_time = 0.2;
    return c;
  }();
  Channel<CycleStatus> cycle;
  Channel<VisionReport> vision;
  const Vec3 part_at_capture{-0.4, 0.5, -0.2};
  const double theta = 0.3;
  const double belt_speed = 0.1;

  // Runs the task over [from, to) s of synchronisation with the effector following its target.
  void run(DriftTask& task, ScriptedWristCamera& camera, double from, double to) {
    if (from == 0) {
      Observation o;
      o.position = part_at_capture;
      o.theta = theta;
      o.identity = plant::PartName::of("ground-truth");
      vision.publish({VisionReport::Stage::analysed, 0.0, 1, 1, o, {}}, 0.0);
    }
    for (int k = static_cast<int>(std::lround(from / kTau)); k * kTau < to; ++k) {
      const double t = k * kTau;
      const Vec3 p_w = part_at_capture + Vec3(belt_speed * t, 0, 0);
      const Vec3 offset = task.output().latest() ? task.output().latest()->value.offset : Vec3::Zero();
      cycle.publish({CyclePhase::synchronise, p_w + offset, p_w + offset, belt_speed}, t);
      camera.effector_mm = vision::Vec2((p_w + offset).x(), (p_w + offset).y()) * 1e3;
      camera.truth = {vision::Vec2(p_w.x() * 1e3 + 3, p_w.y() * 1e3 - 2), theta + 2 * std::numbers::pi / 180};
      task.step({k, t, t});
    }
  }
};

TEST(DriftTask, AimsThenCorrectsByTheMeasuredDrift) {
  Bench b;
  ScriptedWristCamera camera(b.config.camera, b.parts->get("rectangle"));
  DriftTask task(b.config, camera, b.cycle, b.vision);
  b.run(task, camera, 0, 0.45);
  EXPECT_FALSE(task.events().aim_time);  // not before measure_after
  b.run(task, camera, 0.45, 4.0);
  ASSERT_TRUE(task.events().aim_time);
  ASSERT_TRUE(task.events().frame_time);
  EXPECT_EQ(camera.frames, 1);  // one frame per part
  // The frame waits for the aiming move (|R(θ)·(r_p − r_w)| = 60 mm at 100 mm/s) and the settling.
  EXPECT_GE(*task.events().frame_time - *task.events().aim_time, 0.06 / b.config.offset_speed + b.config.settle_time);
  ASSERT_TRUE(task.events().estimate && task.events().estimate->ok())
      << vision::describe(task.events().estimate->refusal);
  const Vec3 offset = task.output().latest()->value.offset;
  EXPECT_NEAR(offset.x(), 3e-3, 0.3e-3);
  EXPECT_NEAR(offset.y(), -2e-3, 0.3e-3);
  EXPECT_NEAR(*task.events().effector_rotation, b.theta + 2 * std::numbers::pi / 180, 0.003);
  // The path task is handed Δθ, to turn the effector to θ + Δθ.
  EXPECT_NEAR(task.output().latest()->value.rotation, 2 * std::numbers::pi / 180, 0.003);
}

TEST(DriftTask, MeasuringOnlyPutsTheTargetBackOnThePart) {
  Bench b;
  b.config.apply = false;
  ScriptedWristCamera camera(b.config.camera, b.parts->get("rectangle"));
  DriftTask task(b.config, camera, b.cycle, b.vision);
  b.run(task, camera, 0, 4.0);
  ASSERT_TRUE(task.events().estimate && task.events().estimate->ok());
  EXPECT_EQ(task.output().latest()->value.offset, Vec3::Zero());
  EXPECT_EQ(task.output().latest()->value.rotation, 0.0);
}

TEST(DriftTask, ARefusedMeasurementCorrectsNothingAndSaysWhy) {
  Bench b;
  ScriptedWristCamera camera(b.config.camera, b.parts->get("rectangle"));
  camera.blind = true;
  DriftTask task(b.config, camera, b.cycle, b.vision);
  b.run(task, camera, 0, 4.0);
  ASSERT_TRUE(task.events().estimate);
  EXPECT_EQ(task.events().estimate->refusal.code, vision::DriftRefusal::Code::too_few_points);
  EXPECT_EQ(task.output().latest()->value.offset, Vec3::Zero());
}

TEST(DriftTask, ThePartMustBeInTheLibrary) {
  Bench b;
  b.config.part = "gear";
  ScriptedWristCamera camera(b.config.camera, b.parts->get("rectangle"));
  EXPECT_THROW(DriftTask(b.config, camera, b.cycle, b.vision), std::invalid_argument);
}

}  // namespace
