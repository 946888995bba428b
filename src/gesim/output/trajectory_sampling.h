// Which steps of a run its trajectory keeps (the trajectoryEvery setting, `gesim run --every`):
// the initial row (step 0, t = 0), every N-th step, and the last planned step, so that a
// trajectory always spans the whole run whatever N divides.
#ifndef GESIM_OUTPUT_TRAJECTORY_SAMPLING_H_
#define GESIM_OUTPUT_TRAJECTORY_SAMPLING_H_

namespace gesim::output {

class TrajectorySampling {
 public:
  // `steps` planned steps, every `every`-th kept. Throws Error for every < 1 or steps < 0.
  TrajectorySampling(int steps, int every);

  // Step 0 is the assembly at t = 0; steps 1..steps the time steps.
  bool Keeps(int step) const { return step == 0 || step == steps_ || step % every_ == 0; }

  // The rows a whole run keeps: 1 + floor(steps / every), plus the last step when every does
  // not divide steps.
  int KeptRows() const;

  int steps() const { return steps_; }
  int every() const { return every_; }

 private:
  int steps_;
  int every_;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_SAMPLING_H_
