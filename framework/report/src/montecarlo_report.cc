#include <smc/report/montecarlo_report.h>

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <smc/compose/montecarlo_run.h>
#include <smc/output/markdown.h>

namespace smc::report {

using namespace smc::compose;
using study::SampleRecord;
using namespace smc::output;

using detail::markdown_cell;

namespace {

using Fraction = study::MonteCarloStatistics::Fraction;

std::string percent(double f) {
  return format_number(100.0 * f, 4) + "%";
}

// "–": what a table shows for a figure that is undefined.
const std::string kUndefined = "–";

std::string p_text(double p) {
  return p > 0.0 ? "p = " + format_number(p, 2) : std::string("p < 1e-300");
}

// "0.59 [0.55, 0.63], p = 1.2e-14".
std::string correlation_text(const study::RankCorrelation& c) {
  return format_number(c.rho, 2) + " [" + format_number(c.interval.lower, 2) + ", " +
         format_number(c.interval.upper, 2) + "], " + p_text(c.p_value);
}

nlohmann::json correlation_json(const std::optional<study::RankCorrelation>& c, std::size_t keys) {
  if (!c) return nullptr;
  return {{"rho", c->rho},
          {"n", c->n},
          {"p_value", c->p_value},
          {"ci95", {c->interval.lower, c->interval.upper}},
          {"significant",
           study::bonferroni_significant(c->p_value, keys, study::MonteCarloStatistics::kAlpha)}};
}

// The significance test's wording: "significant: p × 3 < 0.05 (5%, Bonferroni over the 3 keys)".
std::string mc_significance(std::size_t keys) {
  return "significant: p × " + std::to_string(keys) + " < " +
         format_number(study::MonteCarloStatistics::kAlpha) + " (5%, Bonferroni over the " +
         plural(static_cast<long long>(keys), "key") + ")";
}

// The title, how the samples were drawn, and each key's distribution.
void mc_plan_markdown(std::ostream& out, const MonteCarloJob& job,
                      const study::MonteCarloStatistics& r) {
  out << "# smc montecarlo: " << markdown_cell(job.title.empty() ? job.config_source : job.title)
      << "\n\n"
      << r.samples << " of " << r.planned << " samples"
      << (r.samples < r.planned ? " (INCOMPLETE)" : "") << ", seed " << job.setup.plan.seed << ", "
      << (job.setup.plan.latin_hypercube ? "Latin hypercube" : "independent random") << " sampling"
      << (job.setup.plan.correlation.size() > 0 ? " with correlation" : "") << ", over "
      << job.setup.parameters.size() << " keys, " << describe(job.setup.design)
      << (job.setup.design == StudyDesign::kNominal
              ? " (every sample flies one design: the `design_fingerprint` of samples.csv)"
              : " ([montecarlo] redesign = true: each sample's design knows its plant)")
      << ":\n\n";
  for (const UncertainKey& k : job.setup.parameters) {
    const study::Distribution& d = k.distribution;
    out << "- `" << k.key << "`: " << to_string(d.kind);
    if (d.kind == study::DistributionKind::kNormal ||
        d.kind == study::DistributionKind::kTruncatedNormal) {
      out << " mean " << format_number(d.mean, 6) << " std " << format_number(d.std, 6);
    }
    if (d.kind != study::DistributionKind::kNormal) {
      out << " [" << format_number(d.min, 6) << ", " << format_number(d.max, 6) << "]";
    }
    out << "\n";
  }
}

// "Fractions of the samples flown", and the samples that could not be flown.
void mc_fractions_markdown(std::ostream& out, const study::MonteCarloStatistics& r) {
  out << "\n## Fractions of the " << r.samples
      << " samples flown (95% Wilson intervals)\n\n| | samples | of | fraction | 95% interval "
         "|\n|---|---|---|---|---|\n";
  std::vector<std::string> why;
  for (const Fraction& f : r.fractions) {
    std::string what = f.what;
    for (const std::string& same : f.same_as) {
      what += " = " + same;
      why.push_back(same.rfind("settled", 0) == 0
                        ? "a run settles only once it has completed, so the requirement "
                          "`settled` is the stable row"
                        : "no bound is required, so passing is being stable");
    }
    out << "| " << markdown_cell(what) << " | " << f.count << " | " << f.n << " | "
        << percent(f.fraction) << " | " << percent(f.ci.lower) << " – " << percent(f.ci.upper)
        << " |\n";
  }
  if (!why.empty()) {
    out << "\nVerdicts that are the same by definition share a row: " << join(why, "; ") << ".\n";
  }
  if (r.failed > 0) {
    out << "\n"
        << r.failed << " samples could not be flown; the first, " << markdown_cell(r.first_failure)
        << "\n";
  }
}

// "Quantiles of the completed samples", each metric with the key that drives it most.
void mc_quantiles_markdown(std::ostream& out, std::size_t keys,
                           const study::MonteCarloStatistics& r) {
  out << "\n## Quantiles of the completed samples\n\nn: the completed samples where the metric has "
         "a value, which every figure of its row rests on. Driven most by: the key whose Spearman "
         "ρ with the metric is largest in size, named only when it is "
      << mc_significance(keys)
      << "; ρ with its 95% interval (Fisher's z, variance 1.06/(n − 3)) and two-sided p (Student's "
         "t with n − 2 degrees of freedom).\n\n| metric | n |";
  for (double p : study::statistics_quantiles()) out << " " << format_number(100 * p, 3) << "% |";
  out << " driven most by (Spearman ρ [95%], p) |\n|---|---|";
  for (std::size_t i = 0; i < study::statistics_quantiles().size(); ++i) out << "---|";
  out << "---|\n";
  for (const study::MonteCarloStatistics::Quantiles& q : r.quantiles) {
    out << "| " << markdown_cell(q.metric) << " | " << q.defined << " |";
    for (std::size_t i = 0; i < study::statistics_quantiles().size(); ++i) {
      out << " " << (q.values.empty() ? kUndefined : format_number(q.values[i], 4)) << " |";
    }
    out << " "
        << (q.driver_test ? markdown_cell(q.driver) + " (" + correlation_text(*q.driver_test) + ")"
            : q.tested    ? std::string("no key is significant")
                          : kUndefined)
        << " |\n";
  }
}

// "Rank correlation of each key with each metric".
void mc_correlation_markdown(std::ostream& out, const MonteCarloJob& job,
                             const study::MonteCarloStatistics& r) {
  const std::size_t keys = job.setup.parameters.size();
  out << "\n## Rank correlation of each key with each metric\n\nSpearman ρ [95% interval], "
         "two-sided p, over the n samples of the metric (in its column); bold: "
      << mc_significance(keys) << "; " << kUndefined
      << ": undefined (fewer than 3 samples, or the key or the metric is constant).\n\n| key |";
  for (const study::MonteCarloStatistics::Quantiles& q : r.quantiles) {
    out << " " << markdown_cell(q.metric) << " (n = " << q.defined << ") |";
  }
  out << "\n|---|";
  for (std::size_t i = 0; i < job.setup.metrics.size(); ++i) out << "---|";
  out << "\n";
  for (std::size_t j = 0; j < keys; ++j) {
    out << "| " << markdown_cell(job.setup.parameters[j].key) << " |";
    for (const std::optional<study::RankCorrelation>& c : r.correlation[j]) {
      if (!c) {
        out << " " << kUndefined << " |";
      } else if (study::bonferroni_significant(c->p_value, keys,
                                               study::MonteCarloStatistics::kAlpha)) {
        out << " **" << correlation_text(*c) << "** |";
      } else {
        out << " " << correlation_text(*c) << " |";
      }
    }
    out << "\n";
  }
}

// "The worst samples by" the ranking metric, with their keys.
void mc_worst_markdown(std::ostream& out, const MonteCarloJob& job,
                       const std::vector<SampleRecord>& records,
                       const study::MonteCarloStatistics& r) {
  out << "\n## The " << r.worst.size() << " worst samples by " << markdown_cell(job.setup.rank_by)
      << "\n\n| sample | outcome | " << markdown_cell(job.setup.rank_by) << " |";
  for (const UncertainKey& k : job.setup.parameters) out << " " << markdown_cell(k.key) << " |";
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < job.setup.parameters.size(); ++i) out << "---|";
  out << "\n";
  const std::size_t rank = static_cast<std::size_t>(
      std::find(job.setup.metrics.begin(), job.setup.metrics.end(), job.setup.rank_by) -
      job.setup.metrics.begin());
  for (std::size_t i : r.worst) {
    const SampleRecord& s = records[i];
    out << "| " << s.index << " | " << s.outcome << " | "
        << (s.metrics[rank] ? format_number(*s.metrics[rank], 4) : kUndefined) << " |";
    for (double v : s.values) out << " " << format_number(v, 6) << " |";
    out << "\n";
  }
}

nlohmann::json mc_fractions_json(const study::MonteCarloStatistics& r) {
  nlohmann::json fractions = nlohmann::json::array();
  for (const Fraction& f : r.fractions) {
    fractions.push_back({{"what", f.what},
                         {"same_as", f.same_as},
                         {"count", f.count},
                         {"n", f.n},
                         {"fraction", f.fraction},
                         {"ci95", {f.ci.lower, f.ci.upper}}});
  }
  return fractions;
}

nlohmann::json mc_quantiles_json(std::size_t keys, const study::MonteCarloStatistics& r) {
  nlohmann::json quantiles = nlohmann::json::object();
  for (const study::MonteCarloStatistics::Quantiles& q : r.quantiles) {
    nlohmann::json at = nlohmann::json::object();
    for (std::size_t i = 0; i < q.values.size(); ++i) {
      at[format_number(100 * study::statistics_quantiles()[i], 3)] = q.values[i];
    }
    quantiles[q.metric] = {
        {"defined", q.defined},
        {"quantiles", at},
        {"driver", q.driver.empty() ? nlohmann::json() : nlohmann::json(q.driver)},
        {"driver_spearman", correlation_json(q.driver_test, keys)},
        {"driver_verdict", q.driver_test ? "significant"
                           : q.tested    ? "no key is significant"
                                         : "undefined"}};
  }
  return quantiles;
}

nlohmann::json mc_correlation_json(const MonteCarloJob& job, const study::MonteCarloStatistics& r) {
  const std::size_t keys = job.setup.parameters.size();
  nlohmann::json correlation = nlohmann::json::object();
  for (std::size_t j = 0; j < keys; ++j) {
    nlohmann::json row = nlohmann::json::object();
    for (std::size_t m = 0; m < job.setup.metrics.size(); ++m) {
      row[job.setup.metrics[m]] = correlation_json(r.correlation[j][m], keys);
    }
    correlation[job.setup.parameters[j].key] = row;
  }
  return correlation;
}

nlohmann::json mc_worst_json(const MonteCarloJob& job, const std::vector<SampleRecord>& records,
                             const study::MonteCarloStatistics& r) {
  nlohmann::json worst = nlohmann::json::array();
  for (std::size_t i : r.worst) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t j = 0; j < job.setup.parameters.size(); ++j) {
      values[job.setup.parameters[j].key] = records[i].values[j];
    }
    worst.push_back(
        {{"sample", records[i].index}, {"outcome", records[i].outcome}, {"values", values}});
  }
  return worst;
}

}  // namespace

std::string montecarlo_markdown(const MonteCarloJob& job, const std::vector<SampleRecord>& records,
                                const study::MonteCarloStatistics& r) {
  std::ostringstream out;
  mc_plan_markdown(out, job, r);
  mc_fractions_markdown(out, r);
  mc_quantiles_markdown(out, job.setup.parameters.size(), r);
  mc_correlation_markdown(out, job, r);
  mc_worst_markdown(out, job, records, r);
  out << "\nEach sample is `smc simulate` of the configuration with its keys set (samples.csv "
         "has them to the last digit).\n";
  return out.str();
}

nlohmann::json montecarlo_json(const MonteCarloJob& job, const std::vector<SampleRecord>& records,
                               const study::MonteCarloStatistics& r) {
  const std::size_t keys = job.setup.parameters.size();
  return {{"config_source", job.config_source},
          {"design", describe(job.setup.design)},
          {"redesign", job.setup.design == StudyDesign::kRedesigned},
          {"title", job.title},
          {"samples", r.samples},
          {"planned", r.planned},
          {"seed", job.setup.plan.seed},
          {"rank_by", job.setup.rank_by},
          {"fractions", mc_fractions_json(r)},
          {"quantiles", mc_quantiles_json(keys, r)},
          {"spearman", mc_correlation_json(job, r)},
          {"significance",
           {{"alpha", study::MonteCarloStatistics::kAlpha},
            {"correction", "bonferroni"},
            {"tests", keys},
            {"p_value",
             "two-sided, Student's t with n - 2 degrees of freedom (as scipy.stats.spearmanr)"},
            {"ci95", "Fisher's z, tanh(atanh(rho) +- 1.96 sqrt(1.06 / (n - 3)))"}}},
          {"worst", mc_worst_json(job, records, r)},
          {"failed", r.failed},
          {"first_failure", r.first_failure}};
}

}  // namespace smc::report
