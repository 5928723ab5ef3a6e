// The engine thread's commands, end to end without a window: load a
// checkpoint, step, run one cycle, change a parameter live, save and reload
// a checkpoint, build and prepare a new sample, abandon a preparation.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include "../engine_thread.h"
#include "ratchet/simulation.h"

namespace ratchet::viewer {
namespace {

const std::string kInput = std::string(RATCHET_SOURCE_DIR) + "/assets/golden/input/checkpoint.bin";

// Polls frames until `pred` holds (or 60 s pass).
bool wait_for(EngineThread& e, const std::function<bool(const Frame&)>& pred) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    e.poll();
    if (pred(e.frame())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(EngineThread, CheckpointStepCycleLiveChangeSave) {
  EngineThread e;
  e.send({Command::load_checkpoint, {}, kInput, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.has_snapshot && f.state == EngineState::paused; }))
      << e.frame().message;
  const Frame& f0 = e.frame();
  EXPECT_EQ(f0.snapshot.cycle, 2);
  EXPECT_EQ(f0.step_in_cycle, 0);
  EXPECT_EQ(f0.history.cycles->size(), 2u);
  EXPECT_GT(f0.history.size(), 100u);  // series.csv beside the checkpoint
  const std::uint64_t run = f0.run;
  const std::size_t samples = f0.history.size();

  e.send({Command::step, {}, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.step_in_cycle == 1; }));
  EXPECT_EQ(e.frame().state, EngineState::paused);

  e.send({Command::cycle, {}, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.snapshot.cycle == 3 && f.state == EngineState::paused; }));
  EXPECT_EQ(e.frame().step_in_cycle, 0);
  EXPECT_EQ(e.frame().history.cycles->size(), 3u);
  EXPECT_EQ(e.frame().history.size(), samples + 100u);  // series_per_cycle more
  EXPECT_EQ(e.frame().run, run);

  Scene s = e.frame().scene;
  s.contact.mu = 0.3;
  e.send({Command::set_scene, s, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.scene.contact.mu == 0.3; }));
  s.particles.count = 10;  // not a live change: refused with a message, run untouched
  e.send({Command::set_scene, s, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.message.find("not applied") != std::string::npos; }));
  EXPECT_EQ(e.frame().snapshot.x.size(), 150u);

  const std::string out = std::filesystem::temp_directory_path() / "ratchet_engine_thread_test.bin";
  e.send({Command::save_checkpoint, {}, out, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.message.rfind("saved", 0) == 0; }));
  Simulation back = Simulation::load_checkpoint(out);
  EXPECT_EQ(back.cycle(), 3);
  EXPECT_EQ(back.scene().contact.mu, 0.3);
  std::filesystem::remove(out);

  e.send({Command::run, {}, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::running && f.step_in_cycle > 10; }));
  e.send({Command::pause, {}, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::paused; }));
}

TEST(EngineThread, NewSampleIsPreparedThenRuns) {
  EngineThread e;
  Scene s;
  s.name = "tiny";
  s.particles.count = 40;
  s.loading.t0 = 500;
  e.send({Command::new_sample, s, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::running && f.snapshot.phase == 1; }))
      << e.frame().message;
  EXPECT_EQ(e.frame().snapshot.x.size(), 40u);
  // A second new sample while running replaces the run.
  const std::uint64_t run = e.frame().run;
  s.particles.count = 30;
  e.send({Command::new_sample, s, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [&](const Frame& f) { return f.run != run && f.snapshot.x.size() == 30u; }));
}

TEST(EngineThread, PreparationCanBeAbandoned) {
  EngineThread e;
  Scene big;
  big.particles.count = 3000;  // long enough to interrupt
  e.send({Command::new_sample, big, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::preparing && f.has_snapshot; }));
  e.send({Command::load_checkpoint, {}, kInput, 0.0});  // replaces the preparation at once
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::paused && f.snapshot.x.size() == 150u; }))
      << e.frame().message;
}

TEST(EngineThread, SpeedLimitHoldsTheStepRate) {
  EngineThread e;
  e.send({Command::load_checkpoint, {}, kInput, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::paused; }));
  const std::int64_t s0 = e.frame().total_steps;
  e.send({Command::set_speed, {}, {}, 2000.0});
  e.send({Command::run, {}, {}, 0.0});
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  e.send({Command::pause, {}, {}, 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.state == EngineState::paused; }));
  const std::int64_t n = e.frame().total_steps - s0;
  EXPECT_GT(n, 1000);  // 2000 steps/s for ~1 s (generous bounds: a loaded CI machine)
  EXPECT_LT(n, 3000);
}

TEST(EngineThread, ErrorsAreReportedNotThrown) {
  EngineThread e;
  e.send({Command::load_checkpoint, {}, "/nonexistent/checkpoint.bin", 0.0});
  ASSERT_TRUE(wait_for(e, [](const Frame& f) { return f.message.find("cannot open checkpoint") != std::string::npos; }));
  EXPECT_FALSE(e.frame().has_snapshot);
  e.send({Command::step, {}, {}, 0.0});  // nothing to step: ignored
  e.send({Command::save_checkpoint, {}, "/tmp/never.bin", 0.0});
}

// Two engines on one PhaseLock (the compare mode): with the lock on, the
// unlimited one waits for the one held to 3000 steps/s, so their cycle
// phases stay within the slack; with it off, the unlimited one runs ahead.
TEST(EngineThread, PhaseLockKeepsTwoEnginesTogether) {
  PhaseLock lock;
  EngineThread a(&lock, 0), b(&lock, 1);
  for (EngineThread* e : {&a, &b}) e->send({Command::load_checkpoint, {}, kInput, 0.0});
  for (EngineThread* e : {&a, &b})
    ASSERT_TRUE(wait_for(*e, [](const Frame& f) { return f.has_snapshot && f.state == EngineState::paused; }));
  const double per_step = 1.0 / static_cast<double>(a.frame().steps_per_cycle);
  b.send({Command::set_speed, {}, {}, 3000.0});
  lock.on = true;
  a.send({Command::run, {}, {}, 0.0});
  b.send({Command::run, {}, {}, 0.0});
  double widest = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1500)) {
    widest = std::max(widest, lock.phase[0].load() - lock.phase[1].load());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // A checks before each step: it is never more than the slack and one step ahead.
  EXPECT_LE(widest, lock.slack + per_step);
  EXPECT_GT(lock.phase[1].load(), 2.0 + 1000 * per_step);  // B did run (about 4500 steps)
  lock.on = false;
  ASSERT_TRUE(wait_for(a, [&](const Frame&) { return lock.phase[0].load() - lock.phase[1].load() > 10 * lock.slack; }));
}

}  // namespace
}  // namespace ratchet::viewer
