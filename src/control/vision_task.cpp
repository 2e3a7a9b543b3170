#include "workcell/control/vision_task.hpp"

#include <algorithm>
#include <stdexcept>

namespace workcell::control {

VisionTask::VisionTask(const VisionTaskConfig& config, plant::CameraPort& camera) : config_(config), camera_(camera) {}

void VisionTask::step(const Release& release) {
  const double now = release.actual;
  if (const auto detection = camera_.detection(); detection && !trigger_belt_position_) {
    trigger_belt_position_ = detection->belt_position;
    report_.detect_time = detection->time;
    report_.stage = VisionReport::Stage::detected;
    reports_.publish(report_, now);
  }
  if (!trigger_belt_position_ || delivered_) return;

  // Frames are triggered by the belt encoder every l_f of travel after the detector.
  const int wanted = analysis_ ? analysis_->frames : 1;
  if (taken_ < wanted && camera_.belt_position() >= *trigger_belt_position_ + taken_ * config_.frame_length) {
    if (taken_ == 0) {
      // The analysis of the part's frames: once per part, off the periodic path.
      analysis_ = camera_.take_first_frame();
      if (analysis_->frames < 1 || analysis_->frames > Observation::kMaxFrames ||
          analysis_->processing.size() != static_cast<std::size_t>(analysis_->frames))
        throw std::logic_error("camera port: a part needs 1 to Observation::kMaxFrames frames, each with its time");
      if (analysis_->found) {
        const auto& a = *analysis_;
        observation_ =
            Observation{a.position, a.belt_counts, now, a.theta, a.symmetry, a.identity, a.confidence, a.frames};
      }
    }
    capture_times_[static_cast<std::size_t>(taken_)] = now;
    report_.frames_taken = ++taken_;
    report_.frames_needed = analysis_->frames;
    if (taken_ < analysis_->frames) reports_.publish(report_, now);
    if (taken_ == analysis_->frames) {
      double done = 0.0;
      for (std::size_t i = 0; i < static_cast<std::size_t>(taken_); ++i)
        done = std::max(done, capture_times_[i] + config_.transfer_overhead) + analysis_->processing[i];
      ready_time_ = done + analysis_->matching;
      report_.stage = VisionReport::Stage::acquired;
      reports_.publish(report_, now);
    }
  }
  if (ready_time_ && now >= *ready_time_) {
    if (observation_) {
      report_.stage = VisionReport::Stage::analysed;
      report_.observation = observation_;
    } else {
      report_.stage = VisionReport::Stage::refused;
      report_.refusal = analysis_->refusal;
    }
    reports_.publish(report_, now);
    delivered_ = true;
  }
}

}  // namespace workcell::control
