#include "apps/analyses/sweep/design_export.hpp"

#include <cctype>
#include <set>
#include <stdexcept>

#include "apps/analyses/engine/cusp_export.hpp"

namespace cuspidal {

std::string export_name(const std::string& kind) {
  std::string s;
  for (char ch : kind) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) != 0;
    if (keep) s += ch;
    else if (!s.empty() && s.back() != '_') s += '_';  // one '_' for a run of other characters
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s.front()))) s = "p_" + s;
  return s;
}

ExportDocument design_export_document(const Classification& c, const Geometry& g, const std::string& command) {
  ExportDocument doc;
  doc.command = command;
  doc.d = c.kept.d;
  for (size_t i = 0; i < g.input().text.size(); ++i) doc.context.push_back({GeometryInput::kKeys[i], g.input().text[i]});
  doc.context.push_back({"L1", "the leg length L1 of the design (not scaled)"});
  doc.context.push_back({"t1", "tan(theta1/2)"});
  doc.context.push_back({"route", route_name(c.route)});
  doc.context.push_back({"critical values",
                         "the positive real roots of the norms a^2 - d b^2 of the critical polynomials that are roots "
                         "of a + w b itself (this platform's; the others are the mirror platform's)"});
  if (!c.failure.empty()) doc.context.push_back({"not formed", c.failure});
  if (!c.kept.has_family) return doc;
  std::set<std::string> used;
  // Names unique in the document (two kinds may map to one identifier).
  const auto unique = [&](std::string name) {
    const std::string base = name;
    for (int k = 2; used.count(name); ++k) name = base + "_" + std::to_string(k);
    used.insert(name);
    return name;
  };
  doc.polynomials.push_back(exported(unique("Q"),
                                     "the cusp polynomial Q(t1, L1) over K: for each L1 its real roots in t1 are the t1 "
                                     "of the cusps (primitive over Z)",
                                     c.kept.Q, "L1", "t1"));
  for (const L1Locus& l : c.kept.loci)
    doc.polynomials.push_back(exported(unique(export_name("locus:" + l.name)),
                                       "the locus " + l.name + " of the route in (L1, t1): " + l.reason, l.poly, "L1",
                                       "t1"));
  for (const CriticalPolynomial& p : c.kept.critical) {
    const std::string name = unique("critical_" + export_name(p.kind));
    doc.polynomials.push_back(exported(name, "critical polynomial of kind " + p.kind + ": " + p.meaning, p.poly, "L1"));
    if (p.has_part) {
      ZwPoly part;
      part.a = p.part;
      doc.polynomials.push_back(exported(unique(name + "_part"),
                                         "the factor over Q of the norm of " + name +
                                             " that holds every event of its kind (proved: the rest holds none); "
                                             "its positive roots are the ones isolated",
                                         part, "L1"));
    }
  }
  return doc;
}

}  // namespace cuspidal
