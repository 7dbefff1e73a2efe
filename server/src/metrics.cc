#include "selp/server/metrics.h"

#include <array>
#include <cmath>
#include <sstream>
#include <tuple>

namespace selp::server {
namespace {

// Upper bounds of the latency buckets, in seconds: 0.5 ms to 30 s.
constexpr std::array<double, 15> kLatencyBuckets = {
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
    0.25,   0.5,   1.0,    2.5,   5.0,  10.0,  30.0};

// A label value escaped as the exposition format wants (\\, \", \n).
std::string Escape(std::string_view value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string RenderLabels(const MetricLabels& labels) {
  std::string out;
  for (const auto& [key, value] : labels) {
    if (!out.empty()) out += ',';
    out += key + "=\"" + Escape(value) + "\"";
  }
  return out;
}

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// `name{labels}` or `name{labels,extra}`.
std::string Sample(std::string_view name, const std::string& labels,
                   const std::string& extra = "") {
  std::string all = labels;
  if (!extra.empty()) all += (all.empty() ? "" : ",") + extra;
  return std::string(name) + (all.empty() ? "" : "{" + all + "}");
}

}  // namespace

Metrics::Series& Metrics::SeriesFor(std::string_view name,
                                    std::string_view help, bool histogram,
                                    const MetricLabels& labels) {
  auto family = families_.find(name);
  if (family == families_.end()) {
    family = families_.emplace(std::string(name), Family{}).first;
    family->second.help = std::string(help);
    family->second.histogram = histogram;
  }
  Series& series = family->second.series[RenderLabels(labels)];
  if (histogram && series.buckets.empty()) {
    series.buckets.assign(kLatencyBuckets.size(), 0);
  }
  return series;
}

void Metrics::Add(std::string_view name, std::string_view help,
                  const MetricLabels& labels, double value) {
  if (!(value >= 0)) return;  // counters only go up
  std::lock_guard<std::mutex> lock(mutex_);
  SeriesFor(name, help, false, labels).count += value;
}

void Metrics::ObserveRequest(std::string_view route, std::string_view method,
                             int status, double seconds) {
  const MetricLabels labels = {{"route", std::string(route)},
                               {"method", std::string(method)},
                               {"status", std::to_string(status)}};
  std::lock_guard<std::mutex> lock(mutex_);
  SeriesFor("selp_http_requests_total", "HTTP requests served", false, labels)
      .count += 1;
  Series& h =
      SeriesFor("selp_http_request_duration_seconds",
                "Time from routing to the response being ready", true, labels);
  h.count += 1;
  h.sum += seconds;
  for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i) {
    if (seconds <= kLatencyBuckets[i]) {
      h.buckets[i] += 1;
      break;
    }
  }
}

void Metrics::AddCallback(std::string name, std::string help, std::string type,
                          std::function<double()> read) {
  std::lock_guard<std::mutex> lock(mutex_);
  callbacks_.push_back(
      {std::move(name), std::move(help), std::move(type), std::move(read)});
}

std::string Metrics::Render(
    const std::vector<std::tuple<std::string, std::string, double>>& gauges)
    const {
  std::string out;
  for (const auto& [name, help, value] : gauges) {
    out += "# HELP " + name + " " + help + "\n# TYPE " + name + " gauge\n" +
           name + " " + Number(value) + "\n";
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Callback& c : callbacks_) {
    out += "# HELP " + c.name + " " + c.help + "\n# TYPE " + c.name + " " +
           c.type + "\n" + c.name + " " + Number(c.read()) + "\n";
  }
  for (const auto& [name, family] : families_) {
    out += "# HELP " + name + " " + family.help + "\n# TYPE " + name +
           (family.histogram ? " histogram\n" : " counter\n");
    for (const auto& [labels, series] : family.series) {
      if (!family.histogram) {
        out += Sample(name, labels) + " " + Number(series.count) + "\n";
        continue;
      }
      double cumulative = 0;
      for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i) {
        cumulative += series.buckets[i];
        out += Sample(name + "_bucket", labels,
                      "le=\"" + Number(kLatencyBuckets[i]) + "\"") +
               " " + Number(cumulative) + "\n";
      }
      out += Sample(name + "_bucket", labels, "le=\"+Inf\"") + " " +
             Number(series.count) + "\n";
      out += Sample(name + "_sum", labels) + " " + Number(series.sum) + "\n";
      out +=
          Sample(name + "_count", labels) + " " + Number(series.count) + "\n";
    }
  }
  return out;
}

}  // namespace selp::server
