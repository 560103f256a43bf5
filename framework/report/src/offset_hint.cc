#include <smc/report/offset_hint.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <cmath>

namespace smc::report {

using namespace smc::compose;

namespace {

std::string with_unit(double value, const std::vector<std::string>& units, std::size_t i) {
  const std::string unit = i < units.size() ? units[i] : "";
  const bool bare = unit.empty() || unit == "-" || unit == "1";
  return format_number(value, 3) + (bare ? "" : " " + unit);
}

// The states the unmatched part acts on: those within 10% of its largest entry.
std::string acts_on(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  const double peak = v.cwiseAbs().maxCoeff();
  std::vector<std::string> on;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::abs(v(i)) >= 0.1 * peak) on.push_back(names[static_cast<std::size_t>(i)]);
  }
  return join(on);
}

// The last logged value of a trajectory column, if it has one.
std::optional<double> last_of(const Trajectory& t, const std::string& column) {
  const auto c = position_of(t.columns, column);
  if (!c || t.data.rows() == 0) return std::nullopt;
  return t.data(t.data.rows() - 1, static_cast<Eigen::Index>(*c));
}

// What the design does not see, besides the plant's own nonlinearity: ", with the truth's m
// ([plant.truth]) and [simulation.disturbance]", or "".
std::string offset_unseen(const SimulationJob& job) {
  std::vector<std::string> sources;
  if (!job.truth.overrides.values().empty()) {
    std::vector<std::string> names;
    for (const auto& [name, value] : job.truth.overrides.values()) names.push_back(name);
    sources.push_back("the truth's " + join(names) + " ([plant.truth])");
  }
  if (job.options.disturbance.active()) sources.push_back("[simulation.disturbance]");
  return sources.empty() ? "" : ", with " + join(sources, " and ");
}

// How the offset's likely cause reads.
struct OffsetKind {
  bool exact;      // A term at rounding level: the plant flies as its linear model.
  bool unmatched;  // Mostly outside the range of B (or no split known).
  bool eq21;       // nonlinear_on = "state", which leaves an offset of its own.
};

std::string offset_cause(const SimulationJob& job, const OffsetHint& hint, const OffsetKind& kind) {
  const PlantInfo& info = job.plant.info;
  const std::string also = offset_unseen(job);
  if (kind.exact) {
    return "the plant flies as its linear model here (the term it leaves out is " +
           format_number(hint.term->relative_size, 2) +
           " of the model's own), so the controller itself holds the offset" +
           (kind.eq21 ? std::string(": nonlinear_on = \"state\" (Eq. 21) leaves such an "
                                    "offset, \"error\" does not")
                      : std::string());
  }
  if (!hint.term) {
    return "a constant term the design's linear model leaves out: a nonlinearity away from "
           "the operating point (gravity, a preload)" +
           also + ", or a disturbance the design does not see";
  }
  if (kind.unmatched) {
    return format_number(100.0 * hint.term->unmatched_share, 3) +
           "% of the term the linear model leaves out is unmatched (outside the range "
           "of B: the input cannot cancel it) and acts on " +
           acts_on(hint.term->unmatched, info.state_names) +
           ": a nonlinearity away from the operating point (gravity, a preload)" + also +
           ". A sliding mode rejects only matched terms, so a larger switching gain "
           "shrinks this offset only slowly";
  }
  std::vector<std::string> worth;
  for (Eigen::Index j = 0; j < hint.term->input.size(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    worth.push_back(with_unit(hint.term->input(j), info.input_units, k) + " at " +
                    info.input_names[k]);
  }
  return "a matched term (in the range of B) that the linear model leaves out" + also + ", worth " +
         join(worth) +
         " to cancel; the smoothed switching term cancels it only within its boundary "
         "layer";
}

std::vector<std::string> offset_remedies(const SimulationJob& job, const SimulationResult& result,
                                         const std::string& output, const OffsetKind& kind) {
  std::vector<std::string> remedies;
  if (!kind.unmatched && !kind.exact && job.design) {
    remedies.push_back("a larger switching gain of the " + job.design->design.reaching_law +
                       " law, or a thinner boundary layer (smoothing.delta = " +
                       format_number(job.design->delta) + ")");
  }
  // The trim remedy, unless the design is already about the held command.
  const std::optional<double> command = last_of(result.trajectory, "ref_" + output);
  const auto state = position_of(job.plant.info.state_names, output);
  const bool trimmed_there =
      command && state && job.operating.point.x.size() > static_cast<Eigen::Index>(*state) &&
      std::abs(job.operating.point.x(static_cast<Eigen::Index>(*state)) - *command) <=
          1e-9 * std::max(1.0, std::abs(*command));
  if (!trimmed_there && !kind.exact) {
    remedies.push_back(
        "[plant.trim] with " + output + " = " +
        (command ? format_number(*command, 6) : std::string("the held command")) +
        ": the design is then made about the set point and feeds its input forward, which "
        "removes the offset there (and only there)");
  }
  // (Terminal surfaces refuse integral action.)
  if (!job.design || (!job.design->problem.integral && !job.design->design.surface.terminal)) {
    remedies.push_back(
        "[surface] integral = true: integral action on the tracking error, which removes a "
        "constant offset at every set point");
  }
  if (kind.eq21) {
    remedies.insert(
        remedies.begin(),
        "reaching.nonlinear_on = \"error\": \"state\" (Eq. 21) leaves an offset of its own");
  }
  return remedies;
}

}  // namespace

std::optional<OffsetHint> offset_hint(const SimulationJob& job, const SimulationResult& result,
                                      const Verdict& verdict) {
  if (!verdict.completed || !verdict.settling.steady_offset) return std::nullopt;
  const Metrics& metrics = result.metrics;
  const auto off = std::find_if(metrics.tracking.begin(), metrics.tracking.end(), [&](auto& e) {
    return e.max_abs_final > job.settle.error_band * std::max(e.command_max_abs, e.max_abs);
  });
  if (off == metrics.tracking.end()) return std::nullopt;
  OffsetHint hint;
  hint.output = off->name;
  hint.offset = off->final;
  try {
    hint.term = unmodelled_term(job.operating.model, job.operating.point, result);
  } catch (const InvalidArgument&) {
    hint.term.reset();  // No regular form (m >= n, B rank-deficient): no split to report.
  }
  OffsetKind kind;
  kind.exact = hint.term && hint.term->relative_size <= 1e-6;
  kind.unmatched = !kind.exact && (!hint.term || hint.term->unmatched_share >= 0.5);
  kind.eq21 = job.design && job.design->problem.nonlinear_on == NonlinearOn::kState;
  hint.cause = offset_cause(job, hint, kind);
  hint.remedies = offset_remedies(job, result, off->name, kind);
  return hint;
}

nlohmann::json offset_json(const OffsetHint& hint, const PlantInfo& info) {
  nlohmann::json j = {{"output", hint.output},
                      {"offset", hint.offset},
                      {"cause", hint.cause},
                      {"remedies", hint.remedies}};
  if (hint.term) {
    nlohmann::json d = nlohmann::json::object(), input = nlohmann::json::object();
    for (Eigen::Index i = 0; i < hint.term->d.size(); ++i) {
      d[info.state_names[static_cast<std::size_t>(i)]] = hint.term->d(i);
    }
    for (Eigen::Index k = 0; k < hint.term->input.size(); ++k) {
      input[info.input_names[static_cast<std::size_t>(k)]] = hint.term->input(k);
    }
    j["unmatched_share"] = hint.term->unmatched_share;
    j["relative_size"] = std::isfinite(hint.term->relative_size)
                             ? nlohmann::json(hint.term->relative_size)
                             : nlohmann::json("inf");
    j["unmodelled_rate"] = d;
    j["matched_input"] = input;
  } else {
    j["unmatched_share"] = nullptr;
  }
  return j;
}

}  // namespace smc::report
