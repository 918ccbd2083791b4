// Exclusive stage timing: a scope charges its wall time to its slot, less the time of the scopes
// opened inside it, so that a halo exchange or a check inside the momentum stage is counted in
// its own row and once (StageTimes, solver.h). No MPI.
#pragma once

#include <chrono>

namespace movbed::fluid {

class StageClock {
  using Clock = std::chrono::steady_clock;

 public:
  // Times its scope into `slot`; a null clock times nothing.
  class Scope {
   public:
    // inside_only: time only within another scope (a halo exchange is part of the fluid's cost
    // when a stage calls it, not when the coupler or the output does)
    Scope(StageClock* clock, double& slot, bool inside_only = false) : clock_(clock) {
      if (clock_ && inside_only && !clock_->running_) clock_ = nullptr;
      if (!clock_) return;
      const Clock::time_point now = Clock::now();
      clock_->charge(now);
      outer_ = clock_->running_;
      clock_->running_ = &slot;
    }
    ~Scope() {
      if (!clock_) return;
      clock_->charge(Clock::now());
      clock_->running_ = outer_;
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    StageClock* clock_;
    double* outer_ = nullptr;
  };

 private:
  // Adds the time since the last change to the running slot.
  void charge(Clock::time_point now) {
    if (running_) *running_ += std::chrono::duration<double>(now - since_).count();
    since_ = now;
  }
  double* running_ = nullptr;
  Clock::time_point since_{};
};

}  // namespace movbed::fluid
