#include "apps/edges/io/poly_export.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/json.hpp"

namespace cuspidal {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The terms of p as a sum in the syntax of a CAS: `pow` is "**" or "^", products with '*'.
std::string sum_of_terms(const IntPoly2& p, const std::vector<std::string>& vars, const char* pow) {
  std::string s;
  for (int i = 0; i <= p.deg1(); ++i)
    for (int j = 0; j <= p.deg2(); ++j) {
      const mpz_class& c = p.at(i, j);
      if (c == 0) continue;
      std::string term = c.get_str();
      if (c < 0) term = "(" + term + ")";
      if (i > 0) term += "*" + vars[0] + (i > 1 ? pow + std::to_string(i) : "");
      if (j > 0) term += "*" + vars[1] + (j > 1 ? pow + std::to_string(j) : "");
      s += (s.empty() ? "" : " + ") + term;
    }
  return s.empty() ? "0" : s;
}

std::string comment_lines(const std::string& text, const std::string& prefix) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line)) out += prefix + line + "\n";
  return out;
}

std::string header(const ExportDocument& doc) {
  std::string h = "cuspidal export: " + doc.command + "\n";
  for (const auto& [k, v] : doc.context) h += k + " = " + v + "\n";
  h += "w = sqrt(d); every polynomial is a + w*b with a, b over the integers\n";
  return h;
}

std::string json_text(const ExportDocument& doc) {
  json::Writer w;
  w.begin_object();
  w.key("format").value("cuspidal-polynomials");
  w.key("version").value(1);
  w.key("command").value(doc.command);
  w.key("d").value(doc.d.get_str());
  w.key("w").value(doc.d == 1 ? "1" : "sqrt(d)");
  w.key("context").begin_object();
  for (const auto& [k, v] : doc.context) w.key(k).value(v);
  w.end_object();
  w.key("polynomials").begin_array();
  for (const auto& p : doc.polynomials) {
    w.begin_object();
    w.key("name").value(p.name);
    w.key("meaning").value(p.meaning);
    w.key("variables").begin_array();
    for (const auto& v : p.variables) w.value(v);
    w.end_array();
    // Every nonzero term: the exponents and the exact coefficient a + w b as strings.
    w.key("terms").begin_array();
    const int d1 = std::max(p.a.deg1(), p.b.deg1()), d2 = std::max(p.a.deg2(), p.b.deg2());
    for (int i = 0; i <= d1; ++i)
      for (int j = 0; j <= d2; ++j) {
        const mpz_class a = p.a.get(i, j), b = p.b.get(i, j);
        if (a == 0 && b == 0) continue;
        w.begin_object().key("exponents").begin_array().value(i);
        if (p.variables.size() > 1) w.value(j);
        w.end_array().key("a").value(a.get_str()).key("b").value(b.get_str()).end_object();
      }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str() + "\n";
}

std::vector<std::string> all_variables(const ExportDocument& doc) {
  std::vector<std::string> vars;
  for (const auto& p : doc.polynomials)
    for (const auto& v : p.variables)
      if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(v);
  return vars;
}

std::string sympy_text(const ExportDocument& doc) {
  std::string s = comment_lines(header(doc), "# ");
  s += "# Read with: exec(open(path).read()) or import; `polynomials` maps each name to a sympy expression.\n";
  s += "from sympy import Integer, sqrt, symbols\n\n";
  const auto vars = all_variables(doc);
  std::string names, list;
  for (const auto& v : vars) names += (names.empty() ? "" : ", ") + v, list += (list.empty() ? "" : " ") + v;
  s += names + (vars.size() == 1 ? "," : "") + " = symbols('" + list + "')\n";
  s += "d = Integer(" + doc.d.get_str() + ")\n";
  s += std::string("w = ") + (doc.d == 1 ? "Integer(1)" : "sqrt(d)") + "\n\n";
  s += "polynomials = {}\nmeanings = {}\nparts = {}  # name -> (a, b): the polynomial is a + w*b\n";
  for (const auto& p : doc.polynomials) {
    s += "\n# " + p.meaning + "\n";
    s += "parts['" + p.name + "'] = (Integer(0) + " + sum_of_terms(p.a, p.variables, "**") + ",\n    Integer(0) + " +
         sum_of_terms(p.b, p.variables, "**") + ")\n";
    s += "polynomials['" + p.name + "'] = parts['" + p.name + "'][0] + w*parts['" + p.name + "'][1]\n";
    s += "meanings['" + p.name + "'] = " + json::quote(p.meaning) + "\n";
  }
  return s;
}

std::string maple_text(const ExportDocument& doc) {
  std::string s = comment_lines(header(doc), "# ");
  s += "d := " + doc.d.get_str() + ":\n";
  s += std::string("w := ") + (doc.d == 1 ? "1" : "sqrt(d)") + ":\n";
  for (const auto& p : doc.polynomials) {
    s += "# " + p.meaning + "\n";
    s += p.name + "_a := " + sum_of_terms(p.a, p.variables, "^") + ":\n";
    s += p.name + "_b := " + sum_of_terms(p.b, p.variables, "^") + ":\n";
    s += p.name + " := " + p.name + "_a + w*" + p.name + "_b:\n";
  }
  return s;
}

// Mathematica: no '_' in a symbol, and lower case keeps clear of the built-in names (D, N, C).
std::string mathematica_name(const std::string& name) {
  std::string out;
  for (char c : name)
    if (c != '_') out += char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string mathematica_text(const ExportDocument& doc) {
  std::string s = "(*\n" + header(doc) + "*)\n";
  s += "d = " + doc.d.get_str() + ";\n";
  s += std::string("w = ") + (doc.d == 1 ? "1" : "Sqrt[d]") + ";\n";
  for (const auto& p : doc.polynomials) {
    const std::string n = mathematica_name(p.name);
    s += "(* " + p.name + ": " + p.meaning + " *)\n";
    s += n + "a = " + sum_of_terms(p.a, p.variables, "^") + ";\n";
    s += n + "b = " + sum_of_terms(p.b, p.variables, "^") + ";\n";
    s += n + " = " + n + "a + w*" + n + "b;\n";
  }
  return s;
}

const json::Value& member(const json::Value& v, const char* key) {
  const json::Value* m = v.find(key);
  if (!m) throw InputError(key, "missing in the exported JSON");
  return *m;
}

}  // namespace

ExportFormat export_format(const std::string& path, const std::string& field) {
  if (ends_with(path, ".json")) return ExportFormat::Json;
  if (ends_with(path, ".py")) return ExportFormat::Sympy;
  if (ends_with(path, ".mpl")) return ExportFormat::Maple;
  if (ends_with(path, ".m")) return ExportFormat::Mathematica;
  throw InputError(field, "'" + shown(path) + "': the format is chosen by the extension: .json, .py (sympy), .mpl "
                          "(Maple) or .m (Mathematica)");
}

std::string export_text(const ExportDocument& doc, ExportFormat format) {
  switch (format) {
    case ExportFormat::Json: return json_text(doc);
    case ExportFormat::Sympy: return sympy_text(doc);
    case ExportFormat::Maple: return maple_text(doc);
    case ExportFormat::Mathematica: return mathematica_text(doc);
  }
  throw std::logic_error("export: unknown format");
}

ExportDocument parse_export_json(const std::string& text) {
  const json::Value v = json::parse(text);
  ExportDocument doc;
  doc.command = member(v, "command").text;
  doc.d = mpz_class(member(v, "d").text);
  for (const auto& [k, x] : member(v, "context").object) doc.context.push_back({k, x.text});
  for (const auto& pv : member(v, "polynomials").array) {
    ExportedPolynomial p;
    p.name = member(pv, "name").text;
    p.meaning = member(pv, "meaning").text;
    for (const auto& x : member(pv, "variables").array) p.variables.push_back(x.text);
    int d1 = 0, d2 = 0;
    const auto& terms = member(pv, "terms").array;
    for (const auto& t : terms) {
      const auto& e = member(t, "exponents").array;
      d1 = std::max(d1, std::stoi(e.at(0).text));
      if (e.size() > 1) d2 = std::max(d2, std::stoi(e[1].text));
    }
    p.a = IntPoly2(d1, d2);
    p.b = IntPoly2(d1, d2);
    for (const auto& t : terms) {
      const auto& e = member(t, "exponents").array;
      const int i = std::stoi(e.at(0).text), j = e.size() > 1 ? std::stoi(e[1].text) : 0;
      p.a.at(i, j) = mpz_class(member(t, "a").text);
      p.b.at(i, j) = mpz_class(member(t, "b").text);
    }
    p.a.trim();
    p.b.trim();
    doc.polynomials.push_back(std::move(p));
  }
  return doc;
}

}  // namespace cuspidal
