#include "apps/cli/args.hpp"

namespace cuspidal {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
           const std::set<std::string>& boolean) {
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw InputError(a, "unexpected argument (flags start with --)");
    std::string key = a.substr(2), value;
    bool has_value = false;
    const size_t eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_value = true;
    }
    if (valued.count(key)) {
      if (!has_value) {
        if (i + 1 >= argv.size()) throw InputError("--" + key, "missing value");
        value = argv[++i];
      }
      values_[key] = value;
    } else if (boolean.count(key)) {
      if (has_value) throw InputError("--" + key, "takes no value");
      flags_.insert(key);
    } else {
      throw InputError("--" + key, "unknown flag");
    }
  }
}

std::string Args::get(const std::string& k) const {
  auto it = values_.find(k);
  if (it == values_.end()) throw InputError("--" + k, "is required");
  return it->second;
}

std::string Args::get_or(const std::string& k, const std::string& fallback) const {
  auto it = values_.find(k);
  return it == values_.end() ? fallback : it->second;
}

int Args::get_int(const std::string& k, int fallback, int lo, int hi) const {
  if (!has(k)) return fallback;
  const std::string v = get(k);
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--" + k, "'" + v + "' is not a positive integer");
  const int n = std::stoi(v);
  if (n < lo || n > hi)
    throw InputError("--" + k, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + v);
  return n;
}

RouteChoice route_flag(const Args& args) {
  const std::string text = args.get_or("route", "auto");
  if (auto r = parse_route_choice(text)) return *r;
  throw InputError("--route", "expected auto, paper or whitney, got '" + text + "'");
}

}  // namespace cuspidal
