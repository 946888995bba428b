// The clock of the mechanism view's animation: a trajectory's time span, the current time, and
// play / pause / step / speed. Playing advances the time by the wall time elapsed times the
// speed (a 30 ms timer) and stops at the end; a step moves to the next or previous recorded
// row. Whoever shows the motion listens to TimeChanged.
#ifndef GESIM_APPS_STUDIO_ANIMATION_CONTROLLER_H_
#define GESIM_APPS_STUDIO_ANIMATION_CONTROLLER_H_

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <vector>

namespace gesim::studio {

class AnimationController : public QObject {
  Q_OBJECT

 public:
  explicit AnimationController(QObject* parent = nullptr);

  // The recorded times (increasing); empty stops and clears. The time goes to the first.
  void SetTimes(std::vector<double> times);
  const std::vector<double>& times() const { return times_; }
  bool empty() const { return times_.empty(); }
  double time() const { return time_; }
  double start() const { return times_.empty() ? 0.0 : times_.front(); }
  double end() const { return times_.empty() ? 0.0 : times_.back(); }
  // The recorded row at or before the current time.
  int row() const;
  bool playing() const { return timer_.isActive(); }
  double speed() const { return speed_; }

 public slots:
  void SetTime(double t);  // clamped to the span
  void SetRow(int row);    // the time of a recorded row
  void Play();             // from the start when at the end
  void Pause();
  void StepForward();
  void StepBack();
  void SetSpeed(double speed);  // model seconds per wall second (> 0)

 signals:
  void TimeChanged(double t);
  void PlayingChanged(bool playing);

 private:
  void Tick();

  std::vector<double> times_;
  double time_ = 0.0;
  double speed_ = 1.0;
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_ANIMATION_CONTROLLER_H_
