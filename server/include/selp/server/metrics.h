/// @file
/// Prometheus metrics of selpd, rendered in the text exposition format
/// (version 0.0.4) at GET /metrics. The HTTP layer records every request
/// (count and latency histogram per route, method and status); route
/// handlers add their own counters (e.g. model backend calls).
#pragma once

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace selp::server {

using MetricLabels = std::vector<std::pair<std::string, std::string>>;

/// Thread safety: every method may be called from any thread.
class Metrics {
 public:
  /// Adds `value` (≥ 0) to the counter `name{labels}`. `name` should end in
  /// `_total`; `help` is recorded the first time the name is seen.
  void Add(std::string_view name, std::string_view help,
           const MetricLabels& labels, double value = 1);

  /// Records one HTTP request: `selp_http_requests_total` and the
  /// `selp_http_request_duration_seconds` histogram.
  void ObserveRequest(std::string_view route, std::string_view method,
                      int status, double seconds);

  /// A value read when rendering: `type` is "counter" or "gauge".
  /// Register before serving.
  void AddCallback(std::string name, std::string help, std::string type,
                   std::function<double()> read);

  /// The exposition text; `gauges` are current values rendered with it
  /// (name, help, value).
  [[nodiscard]] std::string Render(
      const std::vector<std::tuple<std::string, std::string, double>>& gauges)
      const;

 private:
  struct Series {
    double count{0};
    double sum{0};
    std::vector<double> buckets;  // histogram only: cumulative at render
  };
  struct Family {
    std::string help;
    bool histogram{false};
    std::map<std::string, Series> series;  // by rendered label set
  };
  Series& SeriesFor(std::string_view name, std::string_view help,
                    bool histogram, const MetricLabels& labels);

  struct Callback {
    std::string name, help, type;
    std::function<double()> read;
  };
  std::vector<Callback> callbacks_;
  mutable std::mutex mutex_;
  std::map<std::string, Family, std::less<>> families_;
};

}  // namespace selp::server
