#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <smc/core/verdict.h>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace smc {

namespace {

std::string trimmed(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::string MetricBound::text() const {
  return path + (at_most ? " <= " : " >= ") + format_number(value);
}

MetricBound parse_bound(const std::string& text) {
  const std::string form =
      "; write it as \"METRIC <= NUMBER\" or \"METRIC >= NUMBER\", e.g. "
      "\"max_abs_error.h <= 50\"";
  const std::size_t op = text.find_first_of("<>");
  if (op == std::string::npos)
    throw InvalidArgument("bound \"" + text + "\" has no <= or >=" + form);
  MetricBound b;
  b.at_most = text[op] == '<';
  const std::size_t rest = op + 1 < text.size() && text[op + 1] == '=' ? op + 2 : op + 1;
  b.path = trimmed(text.substr(0, op));
  const std::string number = trimmed(text.substr(rest));
  if (b.path.empty()) throw InvalidArgument("bound \"" + text + "\" names no metric" + form);
  char* end = nullptr;
  b.value = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(b.value)) {
    throw InvalidArgument("bound \"" + text + "\": '" + number + "' is not a finite number" + form);
  }
  return b;
}

Verdict judge(const SimulationResult& result, const SettleOptions& settle,
              const Requirements& requirements) {
  validate(settle);
  Verdict v;
  v.completed = result.outcome == Outcome::kCompleted;
  v.settling = settling(result, settle);
  if (requirements.settled) {
    v.requirements.push_back({"settled", std::nullopt, v.settling.settled});
  }
  for (const MetricBound& b : requirements.bounds) {
    const std::optional<double> value = metric_value(result.metrics, b.path);
    const bool met = v.completed && value && (b.at_most ? *value <= b.value : *value >= b.value);
    v.requirements.push_back({b.text(), value, met});
  }
  for (const RequirementCheck& c : v.requirements) v.requirements_met = v.requirements_met && c.met;
  return v;
}

}  // namespace smc
