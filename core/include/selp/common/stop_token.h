/// @file
/// Deadline and cancellation for long computations (automaton builds,
/// decoding, simulation). Loops poll `StopToken::ShouldStop()`; the owner of
/// a `StopSource` may cancel from another thread.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "selp/common/error.h"

namespace selp {

/// Thread safety: a StopToken may be polled from several threads; `Cancel`
/// on its StopSource may race with polling (it is an atomic flag).
class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  /// A token that never stops.
  StopToken() = default;

  /// A token that stops once `deadline` has passed.
  static StopToken WithDeadline(Clock::time_point deadline);
  /// A token that stops after `timeout` from now.
  static StopToken WithTimeout(std::chrono::nanoseconds timeout);

  /// True once cancelled or past the deadline.
  [[nodiscard]] bool ShouldStop() const;
  [[nodiscard]] bool cancelled() const;
  [[nodiscard]] std::optional<Clock::time_point> deadline() const {
    return deadline_;
  }

  /// The error to return when stopping: kCancelled or kDeadlineExceeded,
  /// with `reason` "<what>.cancelled" / "<what>.deadline_exceeded".
  [[nodiscard]] Error StopError(std::string_view what) const;

  /// A token that stops when this one does or at `deadline`, whichever is
  /// first (sharing this token's cancellation flag).
  [[nodiscard]] StopToken Tightened(Clock::time_point deadline) const;

 private:
  friend class StopSource;
  std::shared_ptr<const std::atomic<bool>> flag_;
  std::optional<Clock::time_point> deadline_;
};

/// Owns a cancellation flag and hands out tokens that observe it.
class StopSource {
 public:
  StopSource();
  void Cancel();
  [[nodiscard]] StopToken Token() const;
  [[nodiscard]] StopToken Token(StopToken::Clock::time_point deadline) const;

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// Polls `ShouldStop` every `period` calls of `Tick`, so that hot loops pay
/// for a clock read only now and then.
class StopPoller {
 public:
  explicit StopPoller(const StopToken& token, unsigned period = 1024)
      : token_(token), period_(period) {}
  [[nodiscard]] bool Tick() {
    if (++count_ < period_) return false;
    count_ = 0;
    return token_.ShouldStop();
  }

 private:
  const StopToken& token_;
  unsigned period_;
  unsigned count_{0};
};

}  // namespace selp
