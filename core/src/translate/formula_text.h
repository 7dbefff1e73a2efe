// Formula text builders shared by the translator's readers: Spot infix
// syntax, every operand parenthesised, so the text parses unambiguously
// whatever the operands are.
#pragma once

#include <string>
#include <vector>

namespace selp::translate::internal {

using Words = std::vector<std::string>;

inline std::string Par(const std::string& f) { return "(" + f + ")"; }
inline std::string F(const std::string& f) { return "F " + Par(f); }
inline std::string G(const std::string& f) { return "G " + Par(f); }
inline std::string X(const std::string& f) { return "X " + Par(f); }
// (Built by appending: GCC 12 warns falsely (-Wrestrict) on an inlined
// "!" + std::string.)
inline std::string Not(const std::string& f) {
  std::string out = "!(";
  out += f;
  out += ')';
  return out;
}
inline std::string U(const std::string& a, const std::string& b) {
  return Par(a) + " U " + Par(b);
}
inline std::string W(const std::string& a, const std::string& b) {
  return Par(a) + " W " + Par(b);
}
inline std::string R(const std::string& a, const std::string& b) {
  return Par(a) + " R " + Par(b);
}
inline std::string M(const std::string& a, const std::string& b) {
  return Par(a) + " M " + Par(b);
}
inline std::string Implies(const std::string& a, const std::string& b) {
  return Par(a) + " -> " + Par(b);
}
inline std::string Iff(const std::string& a, const std::string& b) {
  return Par(a) + " <-> " + Par(b);
}
inline std::string Join(const std::vector<std::string>& fs,
                        const std::string& op) {
  if (fs.size() == 1) return fs.front();
  std::string out;
  for (const std::string& f : fs) {
    if (!out.empty()) out += " " + op + " ";
    out += Par(f);
  }
  return out;
}
inline std::string And(const std::vector<std::string>& fs) {
  return Join(fs, "&");
}
inline std::string Or(const std::vector<std::string>& fs) {
  return Join(fs, "|");
}
/// f after exactly n steps: X ... X f.
inline std::string NextN(const std::string& f, int n) {
  std::string out = f;
  for (int k = 0; k < n; ++k) out = X(out);
  return out;
}
/// f within the next n steps: X f | X X f | ... (n >= 1).
inline std::string WithinSteps(const std::string& f, int n) {
  std::vector<std::string> alts;
  for (int k = 1; k <= n; ++k) alts.push_back(NextN(f, k));
  return Or(alts);
}

inline std::string Visit(const Words& ps) {
  std::vector<std::string> fs;
  for (const std::string& p : ps) fs.push_back(F(p));
  return And(fs);
}
inline std::string Sequenced(const Words& ps) {
  std::string f = F(ps.back());
  for (std::size_t i = ps.size() - 1; i-- > 0;) f = F(ps[i] + " & " + Par(f));
  return f;
}
inline std::string Patrolling(const Words& ps) {
  std::vector<std::string> fs;
  for (const std::string& p : ps) fs.push_back(G(F(p)));
  return And(fs);
}
inline std::string GlobalAvoidance(const Words& ps) {
  std::vector<std::string> fs;
  for (const std::string& p : ps) fs.push_back(G(Not(p)));
  return And(fs);
}

}  // namespace selp::translate::internal
