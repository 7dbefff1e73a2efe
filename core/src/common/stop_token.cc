#include "selp/common/stop_token.h"

#include <string>

namespace selp {

StopToken StopToken::WithDeadline(Clock::time_point deadline) {
  StopToken token;
  token.deadline_ = deadline;
  return token;
}

StopToken StopToken::WithTimeout(std::chrono::nanoseconds timeout) {
  return WithDeadline(Clock::now() +
                      std::chrono::duration_cast<Clock::duration>(timeout));
}

bool StopToken::cancelled() const {
  return flag_ != nullptr && flag_->load(std::memory_order_relaxed);
}

bool StopToken::ShouldStop() const {
  return cancelled() || (deadline_ && Clock::now() >= *deadline_);
}

Error StopToken::StopError(std::string_view what) const {
  if (cancelled()) {
    return Error{ErrorCode::kCancelled,
                 "the computation was cancelled",
                 std::string(what) + ".cancelled",
                 {}};
  }
  return Error{ErrorCode::kDeadlineExceeded,
               "the computation did not finish before its deadline",
               std::string(what) + ".deadline_exceeded",
               {}};
}

StopToken StopToken::Tightened(Clock::time_point deadline) const {
  StopToken token = *this;
  if (!token.deadline_ || deadline < *token.deadline_) {
    token.deadline_ = deadline;
  }
  return token;
}

StopSource::StopSource() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

void StopSource::Cancel() { flag_->store(true, std::memory_order_relaxed); }

StopToken StopSource::Token() const {
  StopToken token;
  token.flag_ = flag_;
  return token;
}

StopToken StopSource::Token(StopToken::Clock::time_point deadline) const {
  return Token().Tightened(deadline);
}

}  // namespace selp
