#include "gesim/output/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::output {
namespace {

std::string ReadAll(std::FILE* f) {
  std::rewind(f);
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) out.append(buffer, n);
  return out;
}

ProgressOptions Options(double min_interval_s, double bar_delay_s = 0.3) {
  ProgressOptions options;
  options.min_interval_s = min_interval_s;
  options.bar_delay_s = bar_delay_s;
  return options;
}

std::vector<nlohmann::json> Lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));  // throws if bad
  return out;
}

TEST(ProgressTest, ParsesStyles) {
  EXPECT_EQ(ParseProgressStyle("bar"), ProgressStyle::kBar);
  EXPECT_EQ(ParseProgressStyle("jsonl"), ProgressStyle::kJsonl);
  EXPECT_EQ(ParseProgressStyle("none"), ProgressStyle::kNone);
  EXPECT_THROW(ParseProgressStyle("json"), ArgumentError);
}

// The library names the styles; the CLI adds its --progress syntax by the reason.
TEST(ProgressStyle, UnknownStyleNamesTheStylesWithoutCommandLineSyntax) {
  try {
    ParseProgressStyle("json");
    FAIL() << "expected an ArgumentError";
  } catch (const ArgumentError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.reason(), "progress-style");
    EXPECT_NE(m.find("'json'"), std::string::npos) << m;
    EXPECT_NE(m.find("bar, jsonl and none"), std::string::npos) << m;
    EXPECT_EQ(m.find("--"), std::string::npos) << m;
  }
}

TEST(ProgressTest, JsonlEventsParseAndTellTheStory) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(ProgressStyle::kJsonl, f, Options(0.0));
  progress.Start("stewart \"quoted\"", 40, 0.04, 0.001);
  for (int k = 1; k <= 40; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (k == 17) progress.Failure(k, 0.017, "leg3", "no-convergence", 3.1e-4, "a \"quoted\"\nmsg");
    progress.Update(k, k * 0.001);
  }
  progress.Done("failures", 40, 1, 0.02);
  const auto events = Lines(ReadAll(f));
  std::fclose(f);

  ASSERT_GE(events.size(), 4u);
  EXPECT_EQ(events.front()["event"], "start");
  EXPECT_EQ(events.front()["model"], "stewart \"quoted\"");
  EXPECT_EQ(events.front()["steps"], 40);
  EXPECT_EQ(events.back()["event"], "done");
  EXPECT_EQ(events.back()["status"], "failures");
  EXPECT_EQ(events.back()["failures"], 1);
  int progress_events = 0, failures = 0, last_step = 0;
  for (const auto& e : events) {
    if (e["event"] == "progress") {
      ++progress_events;
      EXPECT_GT(e["step"].get<int>(), last_step);
      last_step = e["step"].get<int>();
      EXPECT_EQ(e["steps"], 40);
      EXPECT_NEAR(e["t"].get<double>(), last_step * 0.001, 1e-12);
      EXPECT_GE(e["elapsed_s"].get<double>(), 0.0);
      EXPECT_GE(e["remaining_s"].get<double>(), 0.0);
    } else if (e["event"] == "failure") {
      ++failures;
      EXPECT_EQ(e["group"], "leg3");
      EXPECT_EQ(e["kind"], "no-convergence");
      EXPECT_EQ(e["step"], 17);
      EXPECT_EQ(e["message"], "a \"quoted\"\nmsg");
    }
  }
  // Each step took >= 2 ms, so the stride stays small and several updates come out.
  EXPECT_GE(progress_events, 3);
  EXPECT_EQ(failures, 1);
}

// Every event is written, as JSON, whatever bytes its texts hold (issue 16: a name that was not
// UTF-8 threw in the middle of the stream, which then had no `done`).
TEST(ProgressTest, JsonlSurvivesTextThatIsNotUtf8) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(ProgressStyle::kJsonl, f, Options(0.0));
  progress.Start("bad\xFFname", 2, 0.002, 0.001);
  progress.Failure(1, 0.001, "g\xC0", "no-convergence", 1.0, "m\x80");
  progress.Done("stopped", 1, 1, 0.01, "out/\xFE");
  const auto events = Lines(ReadAll(f));
  std::fclose(f);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0]["model"], "bad\xEF\xBF\xBDname");
  EXPECT_EQ(events[1]["group"], "g\xEF\xBF\xBD");
  EXPECT_EQ(events[2]["event"], "done");
  EXPECT_EQ(events[2]["out"], "out/\xEF\xBF\xBD");
}

TEST(ProgressTest, ThrottledToTheInterval) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(ProgressStyle::kJsonl, f, Options(10.0));
  progress.Start("m", 1000000, 1.0, 1e-6);
  for (int k = 1; k <= 1000000; ++k) progress.Update(k, k * 1e-6);
  progress.Done("ok", 1000000, 0, 0.1);
  const auto events = Lines(ReadAll(f));
  std::fclose(f);
  // start, the first progress update, done: the rest fall inside the 10 s interval.
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[1]["event"], "progress");
  EXPECT_EQ(events[2]["steps_completed"], 1000000);
}

TEST(ProgressTest, BarIsSilentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(ProgressStyle::kBar, f, Options(0.0, 0.0));
  EXPECT_EQ(progress.style(), ProgressStyle::kNone);
  progress.Start("m", 10, 1.0, 0.1);
  for (int k = 1; k <= 10; ++k) progress.Update(k, k * 0.1);
  progress.Done("ok", 10, 0, 0.1);
  EXPECT_EQ(ReadAll(f), "");
  std::fclose(f);
}

TEST(ProgressTest, NoneWritesNothing) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressReporter progress(ProgressStyle::kNone, f);
  progress.Start("m", 10, 1.0, 0.1);
  progress.Failure(3, 0.3, "g", "no-convergence", 1.0, "x");
  progress.Update(10, 1.0);
  progress.Done("ok", 10, 0, 0.1);
  EXPECT_EQ(ReadAll(f), "");
  std::fclose(f);
}

}  // namespace
}  // namespace gesim::output
