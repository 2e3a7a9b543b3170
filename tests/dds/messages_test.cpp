#include <gtest/gtest.h>

#include <cstdint>

#include "workcell/dds/messages.hpp"

using namespace workcell;
using control::CyclePhase;
using control::Stamped;

TEST(DdsMessages, FeedbackSampleSurvivesTheRoundTrip) {
  Stamped<control::FeedbackSample> s;
  s.value.measured_at = 1.25;
  s.value.error = -3e-4;
  s.value.output = 7e-5;
  s.value.actual = Vec3(0.1, -0.2, 0.3);
  s.value.active = true;
  s.time = 1.5;
  s.sequence = 42;
  const workcell_dds_FeedbackSampleMsg m = dds::to_message(s);
  EXPECT_EQ(m.sequence_number, 42u);
  EXPECT_EQ(m.actual.y, -0.2);
  Stamped<control::FeedbackSample> back;
  ASSERT_TRUE(dds::from_message(m, back));
  EXPECT_EQ(back.time, 1.5);
  EXPECT_EQ(back.sequence, 42u);
  EXPECT_EQ(back.value.measured_at, 1.25);
  EXPECT_EQ(back.value.error, -3e-4);
  EXPECT_EQ(back.value.output, 7e-5);
  EXPECT_EQ(back.value.actual, Vec3(0.1, -0.2, 0.3));
  EXPECT_TRUE(back.value.active);
}

TEST(DdsMessages, CycleStatusCarriesThePartOnlyWhenKnown) {
  Stamped<control::CycleStatus> s;
  s.value.phase = CyclePhase::synchronise;
  s.value.command = Vec3(0.4, 0.0, -0.1);
  s.value.part = Vec3(0.2, 0.05, 0.0);
  s.value.belt_speed = 0.125;
  s.time = 2.0;
  s.sequence = 7;
  workcell_dds_CycleStatusMsg m = dds::to_message(s);
  EXPECT_EQ(m.phase, static_cast<std::int32_t>(CyclePhase::synchronise));
  EXPECT_TRUE(m.has_part);
  Stamped<control::CycleStatus> back;
  ASSERT_TRUE(dds::from_message(m, back));
  EXPECT_EQ(back.value.phase, CyclePhase::synchronise);
  EXPECT_EQ(back.value.command, Vec3(0.4, 0.0, -0.1));
  ASSERT_TRUE(back.value.part);
  EXPECT_EQ(*back.value.part, Vec3(0.2, 0.05, 0.0));
  EXPECT_EQ(back.value.belt_speed, 0.125);
  EXPECT_EQ(back.sequence, 7u);

  s.value.part.reset();
  m = dds::to_message(s);
  EXPECT_FALSE(m.has_part);
  ASSERT_TRUE(dds::from_message(m, back));  // `back` had a part: it must be cleared
  EXPECT_FALSE(back.value.part);
}

TEST(DdsMessages, RejectsAPhaseThatDoesNotExist) {
  Stamped<control::CycleStatus> s;
  s.value.phase = CyclePhase::aborted;
  workcell_dds_CycleStatusMsg m = dds::to_message(s);
  Stamped<control::CycleStatus> back;
  EXPECT_TRUE(dds::from_message(m, back));
  m.phase = static_cast<std::int32_t>(CyclePhase::aborted) + 1;
  back.sequence = 99;
  EXPECT_FALSE(dds::from_message(m, back));
  EXPECT_EQ(back.sequence, 99u);  // untouched
  m.phase = -1;
  EXPECT_FALSE(dds::from_message(m, back));
}

TEST(DdsMessages, CounterSampleSurvivesTheRoundTripAndANegativeReleaseIsRefused) {
  Stamped<control::CounterSample> s;
  s.value.release = 12;
  s.value.registers = {1, 65535, 300, 0, 40000, 7};
  s.value.preset_angles = {0.1, -1.5, 3.0, 0.0, -0.25, 2.0};
  s.time = 0.3456;
  s.sequence = 13;
  workcell_dds_CounterSampleMsg m = dds::to_message(s);
  EXPECT_EQ(m.registers[1], 65535);
  Stamped<control::CounterSample> back;
  ASSERT_TRUE(dds::from_message(m, back));
  EXPECT_EQ(back.value.release, 12);
  EXPECT_EQ(back.value.registers, s.value.registers);
  EXPECT_EQ(back.value.preset_angles, s.value.preset_angles);
  EXPECT_EQ(back.time, 0.3456);
  EXPECT_EQ(back.sequence, 13u);
  m.release = -1;
  EXPECT_FALSE(dds::from_message(m, back));
  EXPECT_EQ(back.value.release, 12);  // unchanged
}

TEST(DdsMessages, CameraSampleCarriesTheDetectionAndTheAnalysisOnlyWhenThere) {
  Stamped<control::CameraSample> s;
  s.value.belt_counts = 123456;
  s.value.resolution = 1e-4;
  s.value.detection = plant::CameraPort::DetectorEvent{1.234, 0.5};
  auto& a = s.value.analysis.emplace();
  a.found = true;
  a.position = Vec3(0.1, 0.02, -0.2);
  a.theta = 0.7;
  a.identity = plant::PartName::of("bracket");
  a.frames = 3;
  a.processing = {0.01, 0.02, 0.03};
  a.matching = 0.05;
  s.time = 1.25;
  s.sequence = 9;
  auto m = dds::to_message(s);
  Stamped<control::CameraSample> back;
  ASSERT_TRUE(dds::from_message(m, back));
  EXPECT_EQ(back.sequence, 9u);
  EXPECT_EQ(back.value.belt_counts, 123456);
  ASSERT_TRUE(back.value.detection);
  EXPECT_EQ(back.value.detection->belt_position, 0.5);
  ASSERT_TRUE(back.value.analysis);
  EXPECT_EQ(back.value.analysis->identity.view(), "bracket");
  EXPECT_EQ(back.value.analysis->position, Vec3(0.1, 0.02, -0.2));
  EXPECT_EQ(back.value.analysis->processing, (std::vector<double>{0.01, 0.02, 0.03}));
  EXPECT_EQ(back.value.analysis->matching, 0.05);

  // Neither in the next sample: both cleared.
  s.value.detection.reset();
  s.value.analysis.reset();
  ASSERT_TRUE(dds::from_message(dds::to_message(s), back));
  EXPECT_FALSE(back.value.detection);
  EXPECT_FALSE(back.value.analysis);

  // A frame count no part has is refused, and nothing changes.
  m.analysis.frames = 65;
  back.sequence = 99;
  EXPECT_FALSE(dds::from_message(m, back));
  EXPECT_EQ(back.sequence, 99u);
}

TEST(DdsMessages, VisionProgressCarriesTheReportAndTheSampleItAnswers) {
  Stamped<control::VisionProgress> s;
  s.value.through_sample = 41;
  s.sequence = 41;
  Stamped<control::VisionProgress> back;
  ASSERT_TRUE(dds::from_message(dds::to_message(s), back));
  EXPECT_EQ(back.value.through_sample, 41u);
  EXPECT_FALSE(back.value.report);  // none yet

  control::VisionReport r;
  r.stage = control::VisionReport::Stage::analysed;
  r.detect_time = 1.5;
  r.frames_taken = r.frames_needed = 3;
  r.observation =
      control::Observation{Vec3(0.3, 0.01, -0.2), 777, 1.6, 0.25, 3.14159, plant::PartName::of("disc"), 0.9, 3};
  s.value.report = Stamped<control::VisionReport>{r, 2.5, 4};
  auto m = dds::to_message(s);
  ASSERT_TRUE(dds::from_message(m, back));
  ASSERT_TRUE(back.value.report);
  EXPECT_EQ(back.value.report->sequence, 4u);
  EXPECT_EQ(back.value.report->time, 2.5);
  const auto& v = back.value.report->value;
  EXPECT_EQ(v.stage, control::VisionReport::Stage::analysed);
  EXPECT_EQ(v.frames_needed, 3);
  ASSERT_TRUE(v.observation);
  EXPECT_EQ(v.observation->belt_counts, 777);
  EXPECT_EQ(v.observation->identity.view(), "disc");
  EXPECT_EQ(v.observation->position, Vec3(0.3, 0.01, -0.2));

  m.stage = 4;  // after refused
  EXPECT_FALSE(dds::from_message(m, back));
}
