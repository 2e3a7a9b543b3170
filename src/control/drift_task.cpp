#include "workcell/control/drift_task.hpp"

#include <algorithm>
#include <stdexcept>

namespace workcell::control {

namespace {

constexpr double kMm = 1e-3;

Vec3 in_metres(const vision::Vec2& mm) { return {mm.x() * kMm, mm.y() * kMm, 0.0}; }

}  // namespace

DriftTask::DriftTask(const DriftCorrectionConfig& config, plant::WristCameraPort& camera,
                     const Channel<CycleStatus>& cycle, const Channel<VisionReport>& vision)
    : config_(config), camera_(camera), cycle_(cycle), vision_(vision) {
  if (!config_.parts) throw std::invalid_argument("the drift task needs the parts library");
  for (const auto& part : config_.parts->parts()) {
    estimators_.emplace_back(part, config_.camera);
    names_.push_back(part.name());
  }
  if (std::find(names_.begin(), names_.end(), config_.part) == names_.end())
    throw std::invalid_argument("the drift task's part \"" + config_.part + "\" is not in the parts library");
}

const vision::DriftEstimator* DriftTask::estimator_for(const plant::PartName& identity) const {
  for (const std::string_view name : {identity.view(), std::string_view(config_.part)}) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it != names_.end()) return &estimators_[static_cast<std::size_t>(it - names_.begin())];
  }
  return nullptr;
}

void DriftTask::step(const Release& release) {
  const double now = release.actual;
  if (const auto r = vision_.fresh(); r && r->value.observation) observation_ = r->value.observation;
  const auto status = cycle_.latest();
  // The path task added the offset published last; p_w itself is the part as the belt carries it.
  const Vec3 offset_seen = offset_;
  const bool synchronising = status && status->value.phase == CyclePhase::synchronise && status->value.part;
  if (!synchronising || !observation_) {
    if (status && status->value.phase > CyclePhase::synchronise) stage_ = Stage::done;
    return;
  }
  if (!synchronising_since_) synchronising_since_ = now;
  const Vec3 part = *status->value.part - offset_seen;
  const double theta = observation_->theta;
  const auto* estimator = estimator_for(observation_->identity);
  const vision::PlanePose primary{{part.x() / kMm, part.y() / kMm}, theta};

  switch (stage_) {
    case Stage::waiting:
      if (now - *synchronising_since_ + 1e-12 < config_.measure_after || !estimator) break;
      // The effector's target where the window is centred on M (I.11's P_r), from the part's centroid.
      goal_ = in_metres(estimator->aiming_effector(primary).position_mm - primary.position_mm);
      events_.aim_time = now;
      stage_ = Stage::aiming;
      break;
    case Stage::aiming:
      if ((offset_ - goal_).norm() < 1e-9) {
        settled_since_ = now;
        stage_ = Stage::settling;
      }
      break;
    case Stage::settling: {
      if (now - *settled_since_ + 1e-12 < config_.settle_time) break;
      const plant::WristFrame frame = camera_.take_frame();
      events_.frame_time = now;
      events_.strobe_not_ready = !frame.taken;
      stage_ = Stage::done;
      goal_ = Vec3::Zero();
      if (!frame.taken) break;
      // The primary pose now: where the belt has carried the part the primary image saw.
      const auto estimate = estimator->estimate(primary, frame.effector, frame.boundary);
      events_.estimate = estimate;
      if (!estimate.ok()) break;
      // From the aiming pose to the drifted centroid, turned by Δθ: the compensation r'_e (I.13).
      const vision::PlanePose aim = estimator->aiming_effector(primary);
      const vision::PlanePose move = vision::compensation(aim, primary, estimate);
      events_.effector_rotation = aim.theta_rad + move.theta_rad;
      if (config_.apply) {
        goal_ = in_metres(aim.position_mm + move.position_mm - primary.position_mm);
        rotation_ = move.theta_rad;  // Δθ: the path task turns the effector to θ + Δθ at its own speed
      }
      break;
    }
    case Stage::done: break;
  }
  // The offset moves toward its goal no faster than the robot should follow it.
  const double step = config_.offset_speed * (last_step_ ? now - *last_step_ : 0.0);
  last_step_ = now;
  const Vec3 to_goal = goal_ - offset_;
  offset_ = to_goal.norm() <= step ? goal_ : Vec3(offset_ + to_goal.normalized() * step);
  output_.publish({offset_, rotation_}, now);
}

}  // namespace workcell::control
