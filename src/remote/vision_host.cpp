#include "workcell/remote/vision_host.hpp"

#include "host_loop.hpp"
#include "workcell/control/camera_sample.hpp"
#include "workcell/control/vision_task.hpp"

namespace workcell::remote {

namespace {

using detail::ns;

// The camera port as the link thread saw it at the sample being processed.
class ForwardedCamera final : public plant::CameraPort {
 public:
  void set(const control::CameraSample& sample) {
    sample_ = sample;
    if (sample.analysis) analysis_ = sample.analysis;
  }
  std::optional<DetectorEvent> detection() const override { return sample_.detection; }
  double belt_position() const override { return static_cast<double>(sample_.belt_counts) * sample_.resolution; }
  // The link thread took it from the cell with the part's detection, which comes before its first
  // frame is due.
  plant::FrameAnalysis take_first_frame() override {
    if (analysis_) return *analysis_;
    plant::FrameAnalysis none;
    none.processing.assign(1, 0.0);
    return none;
  }
  // The record takes the refusal's words from the link thread's own port.
  std::string refusal_detail() const override { return {}; }

 private:
  control::CameraSample sample_;
  std::optional<plant::FrameAnalysis> analysis_;
};

}  // namespace

HostReport run_vision_host(const sim::Scenario& s, const HostOptions& o, const std::atomic<bool>* stop) {
  HostReport report;
  const auto topics = session_topics(o.session);
  const auto sensor_period = ns(s.simulation.fine_step);
  dds::Participant participant(o.dds_domain);
  dds::ChannelTransport<control::CameraSample> samples(participant, topics.camera, dds::camera_qos(sensor_period),
                                                       dds::End::reader);
  control::Channel<control::VisionProgress> progress;
  progress.use(std::make_unique<dds::ChannelTransport<control::VisionProgress>>(
      participant, topics.vision, dds::vision_qos(sensor_period), dds::End::writer));
  detail::apply_scheduling(o, report);

  ForwardedCamera camera;
  control::VisionTask task(s.controller.vision, camera);
  std::int64_t index = 0;
  detail::serve(
      samples, "camera samples", o, stop, report, [](const auto&) {},
      [&](const control::Stamped<control::CameraSample>& sample) {
        camera.set(sample.value);
        task.step({index++, sample.time, sample.time});
        progress.publish({task.reports().latest(), sample.sequence}, sample.time);
      });
  return report;
}

}  // namespace workcell::remote
