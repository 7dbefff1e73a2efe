// consumer URL: talks to a running selpd through the installed selp::client
// and exits 0 if health, a check, an equivalence and a decoded problem all
// come back as expected; otherwise prints what differed and exits 1.
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "selp/client/client.h"

namespace {

int failures = 0;

void Expect(bool ok, const std::string& what) {
  if (!ok) {
    std::cerr << "consumer: FAILED: " << what << "\n";
    ++failures;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer http://127.0.0.1:PORT\n";
    return 2;
  }
  selp::ClientOptions options;
  options.read_timeout = std::chrono::seconds(30);
  selp::Client client(argv[1], options);

  const auto health = client.Healthz();
  Expect(health && (*health)["status"] == "ok", "GET /healthz");

  const auto check = client.Check({{"formula", "F lab & G !office"},
                                   {"plan", {"office", "lab"}},
                                   {"props", {"lab", "office"}}});
  Expect(check && (*check)["accepted"] == false, "POST /check rejects");
  if (check) std::cout << "check: " << check->dump() << "\n";

  const auto equivalent = client.Equivalent({{"a", "F a"}, {"b", "!G !a"}});
  Expect(equivalent && (*equivalent)["equivalent"] == true, "POST /equivalent");

  const auto bad = client.Equivalent({{"a", "F (a &"}, {"b", "a"}});
  Expect(!bad, "a bad formula is an error");
  if (!bad) {
    const selp::Error& e = bad.error();
    std::cout << "problem: " << e.ToString() << "\n";
    Expect(e.code == selp::ErrorCode::kInvalidArgument, "INVALID_ARGUMENT");
    Expect(e.reason.rfind("ltl.parse.", 0) == 0, "reason ltl.parse.*");
    Expect(!e.violations.empty() && e.violations[0].pointer == "/a",
           "violation at /a");
  }
  if (failures == 0) std::cout << "consumer: ok\n";
  return failures == 0 ? 0 : 1;
}
