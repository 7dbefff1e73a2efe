#include "selp/domain/domain.h"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "builtin_domains.h"

namespace selp::domain {
namespace {

using nlohmann::json;

// The registry: built-in domains first, plug-ins in registration order.
// Entries are never removed, so Domain pointers and names stay valid.
class Registry {
 public:
  Registry() {
    domains_.push_back(internal::MakeDroneDomain());
    domains_.push_back(internal::MakeTabletopDomain());
  }
  static Registry& Get() {
    static Registry registry;
    return registry;
  }
  Result<void> Add(std::unique_ptr<const Domain> domain) {
    const std::string_view name = domain ? domain->name() : "";
    bool valid = !name.empty();
    for (char c : name) valid = valid && (c == '_' || (c >= 'a' && c <= 'z'));
    if (!valid) {
      return MakeError(
          ErrorCode::kInvalidArgument, "domain.invalid_name",
          "a domain's name must be [a-z_]+, not '" + std::string(name) + "'");
    }
    std::lock_guard lock(mutex_);
    for (const auto& d : domains_) {
      if (d->name() == name) {
        return MakeError(ErrorCode::kInvalidArgument, "domain.duplicate",
                         "a domain called '" + std::string(name) +
                             "' is registered already");
      }
    }
    domains_.push_back(std::move(domain));
    return {};
  }
  const Domain* Find(std::string_view name) {
    std::lock_guard lock(mutex_);
    for (const auto& d : domains_) {
      if (d->name() == name) return d.get();
    }
    return nullptr;
  }
  std::vector<std::string> Names() {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& d : domains_) out.emplace_back(d->name());
    return out;
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<const Domain>> domains_;
};

}  // namespace

std::optional<Vec3> EnvReader::ReadVec3(const json* v,
                                        const std::string& pointer,
                                        bool positive) {
  if (v == nullptr) return std::nullopt;
  if (!v->is_array() || v->size() != 3) {
    Fail(pointer, "must be an array of three numbers");
    return std::nullopt;
  }
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i) {
    const json& x = (*v)[i];
    if (!x.is_number() || !std::isfinite(x.get<double>()) ||
        std::fabs(x.get<double>()) > 1e6 ||
        (positive && x.get<double>() <= 0)) {
      Fail(pointer + "/" + std::to_string(i),
           positive ? "must be a positive finite number (metres)"
                    : "must be a finite number (metres, |x| <= 1e6)");
      return std::nullopt;
    }
    out[i] = x.get<double>();
  }
  return out;
}

void EnvReader::Absorb(Result<void> r) {
  if (!r) {
    for (Violation& v : r.error().violations) violations_.push_back(v);
  }
}

void EnvReader::Fail(std::string pointer, std::string detail) {
  violations_.push_back({std::move(pointer), std::move(detail), std::nullopt});
}

void EnvReader::CheckId(const std::optional<std::string>& id,
                        const std::string& pointer,
                        std::set<std::string>& seen) {
  if (!id) return;
  if (!IsValidId(*id)) {
    Fail(pointer, "'" + *id + "' is not a valid id ([a-z_][a-z0-9_]*)");
  } else if (!seen.insert(*id).second) {
    Fail(pointer, "duplicate id '" + *id + "'");
  }
}

Error EnvReader::ToError() const {
  std::string message;
  for (const Violation& v : violations_) {
    if (!message.empty()) message += "; ";
    message += v.pointer + " " + v.detail;
  }
  return Error{ErrorCode::kInvalidArgument, "invalid environment: " + message,
               "env.invalid", violations_};
}

Result<void> RegisterDomain(std::unique_ptr<const Domain> domain) {
  return Registry::Get().Add(std::move(domain));
}

const Domain* FindDomain(std::string_view name) {
  return Registry::Get().Find(name);
}

std::vector<std::string> DomainNames() { return Registry::Get().Names(); }

std::string KnownDomains() {
  const std::vector<std::string> names = DomainNames();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ");
    out += "\"" + names[i] + "\"";
  }
  return out;
}

Result<const Domain*> DomainNamed(std::string_view name,
                                  const std::string& pointer) {
  if (const Domain* d = FindDomain(name)) return d;
  const std::string known = KnownDomains();
  return MakeError(
      ErrorCode::kInvalidArgument, "env.unknown_domain",
      "unknown domain '" + std::string(name) + "' (expected " + known + ")",
      {Violation{pointer, "must be " + known, std::nullopt}});
}

const Domain& DomainOf(DomainKind kind) {
  const Domain* d = FindDomain(kind.name());
  if (d == nullptr) {
    throw std::logic_error("selp: domain '" + std::string(kind.name()) +
                           "' is not registered");
  }
  return *d;
}

const Domain& DomainOf(const Environment& env) { return DomainOf(env.kind); }

}  // namespace selp::domain
