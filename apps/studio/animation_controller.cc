#include "animation_controller.h"

#include <algorithm>

namespace gesim::studio {

AnimationController::AnimationController(QObject* parent) : QObject(parent) {
  timer_.setInterval(30);
  connect(&timer_, &QTimer::timeout, this, &AnimationController::Tick);
}

void AnimationController::SetTimes(std::vector<double> times) {
  Pause();
  times_ = std::move(times);
  time_ = start();
  emit TimeChanged(time_);
}

int AnimationController::row() const {
  if (times_.empty()) return -1;
  const auto it = std::upper_bound(times_.begin(), times_.end(), time_);
  return std::max(0, static_cast<int>(it - times_.begin()) - 1);
}

void AnimationController::SetTime(double t) {
  const double clamped = std::clamp(t, start(), end());
  if (clamped == time_) return;
  time_ = clamped;
  emit TimeChanged(time_);
}

void AnimationController::SetRow(int row) {
  if (times_.empty()) return;
  SetTime(times_[static_cast<std::size_t>(std::clamp(row, 0, int(times_.size()) - 1))]);
}

void AnimationController::Play() {
  if (times_.size() < 2 || playing()) return;
  if (time_ >= end()) SetTime(start());
  clock_.start();
  timer_.start();
  emit PlayingChanged(true);
}

void AnimationController::Pause() {
  if (!playing()) return;
  timer_.stop();
  emit PlayingChanged(false);
}

void AnimationController::StepForward() {
  Pause();
  // The first recorded time after the current one.
  const auto it = std::upper_bound(times_.begin(), times_.end(), time_);
  if (it != times_.end()) SetTime(*it);
}

void AnimationController::StepBack() {
  Pause();
  const auto it = std::lower_bound(times_.begin(), times_.end(), time_);
  if (it != times_.begin()) SetTime(*(it - 1));
}

void AnimationController::SetSpeed(double speed) {
  if (speed > 0.0) speed_ = speed;
}

void AnimationController::Tick() {
  const double elapsed = 1e-3 * static_cast<double>(clock_.restart());
  SetTime(time_ + elapsed * speed_);
  if (time_ >= end()) Pause();
}

}  // namespace gesim::studio
