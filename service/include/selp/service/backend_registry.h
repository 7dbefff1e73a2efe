/// @file
/// The named model backends a request may pick with `backend`: the
/// embedded ones, plus those selpd reads from its backends file.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "selp/common/error.h"
#include "selp/plan/model_backend.h"

namespace selp::service {

/// Named model backends a request may pick with `backend`.
/// Thread safety: filled at start-up, read-only afterwards.
class BackendRegistry {
 public:
  /// The embedded backends: "embedded" (trained weights, the default) and
  /// "embedded_untrained" (the without-fine-tuning ablation).
  static BackendRegistry WithEmbedded();
  void Add(std::string name, std::shared_ptr<plan::ModelBackend> backend);
  /// The backend called `name`, or backend.unknown (pointer /backend).
  [[nodiscard]] Result<std::shared_ptr<plan::ModelBackend>> Find(
      const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::vector<std::pair<std::string, std::shared_ptr<plan::ModelBackend>>>
      backends_;
};

}  // namespace selp::service
