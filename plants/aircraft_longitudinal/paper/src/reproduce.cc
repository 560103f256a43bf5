#include <smc/paper/reproduce.h>

#include <paper/paper_examples.h>
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

#include <smc/output/json_values.h>
#include <smc/report/run_report.h>

namespace smc::paper {

using namespace compose;  // The paper's cases are configurations flown by compose.

namespace {

std::string fmt(double v, int digits = 3) {
  return format_number(v, digits);
}

struct CaseSpec {
  const char* id;
  const char* description;
  const char* example;
  std::vector<std::string> overrides;
};

constexpr double kErrorBand = 0.05;

const std::vector<CaseSpec>& case_specs() {
  static const std::vector<CaseSpec> specs = {
      {"ex1", "Ex. 1, h(0) = 10 ft, rho = 1, delta = 0.5", "example1", {}},
      // The reaching claims read these two logs at every step.
      {"ex1_delta0",
       "Ex. 1, discontinuous law (delta = 0)",
       "example1",
       {"smoothing.delta=0", "simulation.output_every=1"}},
      {"ex1_linear",
       "Ex. 1, linear part alone (rho = 0)",
       "example1",
       {"reaching.rho=0", "simulation.output_every=1"}},
      {"ex2", "Ex. 2, 50 ft/s ramp for 4 s, our design", "example2", {}},
      {"ex2_printed", "Ex. 2, printed gains", "example2_printed", {}},
      {"ex3_dA", "Ex. 3, A_LO +50%, our design", "example3_dA", {}},
      {"ex3_dA_printed", "Ex. 3, A_LO +50%, printed gains", "example3_dA_printed", {}},
      {"ex3_dB25", "Ex. 3, B_LO -25%, our design", "example3_dB", {}},
      {"ex3_dB25_printed", "Ex. 3, B_LO -25%, printed gains", "example3_dB_printed", {}},
      {"ex3_dB50", "Ex. 3, B_LO -50%, our design", "example3_dB", {"plant.truth.dB_LO=-0.5"}},
      {"ex3_dB50_printed",
       "Ex. 3, B_LO -50%, printed gains",
       "example3_dB_printed",
       {"plant.truth.dB_LO=-0.5"}},
      {"ex3_act_nominal",
       "Ex. 3 design, nominal 20 rad/s elevator (baseline)",
       "example3_actuator",
       {"plant.truth.elevator_bandwidth=20"}},
      {"ex3_act50", "Ex. 3, elevator actuator 50% slower (10 rad/s)", "example3_actuator", {}},
      {"ex3_act75",
       "Ex. 3, elevator actuator 75% slower (5 rad/s)",
       "example3_actuator",
       {"plant.truth.elevator_bandwidth=5"}},
      {"ex3_act50_printed",
       "Ex. 3, actuator 50% slower, printed dB-case gains (same Lambda3*)",
       "example3_dB_printed",
       {"plant.truth.dB_LO=0", "plant.truth.elevator_bandwidth=10"}},
      {"ex3_act75_printed",
       "Ex. 3, actuator 75% slower, printed dB-case gains (same Lambda3*)",
       "example3_dB_printed",
       {"plant.truth.dB_LO=0", "plant.truth.elevator_bandwidth=5"}},
  };
  return specs;
}

const ReproductionCase& find(const Reproduction& r, const std::string& id) {
  for (const auto& c : r.cases) {
    if (c.id == id) return c;
  }
  throw Error("reproduce: no case '" + id + "'");
}

double state_max(const ReproductionCase& c, const std::string& name) {
  for (const auto& e : c.result.metrics.states) {
    if (e.name == name) return e.max_abs;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double tracking_max(const ReproductionCase& c) {
  return c.result.metrics.tracking.empty() ? std::numeric_limits<double>::quiet_NaN()
                                           : c.result.metrics.tracking.front().max_abs;
}

double residual(const ReproductionCase& c) {
  return c.result.metrics.tracking.empty() ? std::numeric_limits<double>::quiet_NaN()
                                           : c.result.metrics.tracking.front().max_abs_final;
}

const InputMetrics& input(const ReproductionCase& c, std::size_t j) {
  return c.result.metrics.inputs.at(j);
}

// Columns of a trajectory by name.
Eigen::Index column(const Trajectory& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i] == name) return static_cast<Eigen::Index>(i);
  }
  throw Error("reproduce: no column '" + name + "'");
}

// First logged t after which ‖s‖ ≤ fraction · max ‖s‖ holds to the end (reaching_index).
double reaching_at(const ReproductionCase& c, double fraction) {
  const Trajectory& t = c.result.trajectory;
  const Eigen::Index s1 = column(t, "s1");
  const Eigen::Index ns = c.job.make_controller()->num_sliding();
  Eigen::VectorXd norms(t.data.rows());
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) norms(r) = t.data.row(r).segment(s1, ns).norm();
  const std::optional<Eigen::Index> reached =
      reaching_index(norms, fraction * (norms.size() > 0 ? norms.maxCoeff() : 0.0));
  return reached ? t.data(*reached, 0) : std::numeric_limits<double>::infinity();
}

// Whether the elevator (input 0) is at a limit at some logged instant within [t0, t1].
bool elevator_saturated_within(const ReproductionCase& c, double t0, double t1) {
  const Trajectory& t = c.result.trajectory;
  const PlantInfo& info = c.job.plant.info;
  const Eigen::Index col = column(t, "actual_" + info.input_names.front());
  const double lo = info.input_min.empty() ? -INFINITY : info.input_min.front();
  const double hi = info.input_max.empty() ? INFINITY : info.input_max.front();
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    const double time = t.data(r, 0);
    if (time >= t0 && time <= t1 && (t.data(r, col) <= lo || t.data(r, col) >= hi)) return true;
  }
  return false;
}

// "handled": the one settled test (verdict.h), with the band the paper's cases are read with.
bool settles(const ReproductionCase& c) {
  return judge(c.job, c.result).settling.settled;
}

std::string verdict(const ReproductionCase& c) {
  if (!c.result.completed()) return "diverged (" + c.result.message + ")";
  return std::string(settles(c) ? "settles" : "does not settle") + ": max |e| " +
         fmt(tracking_max(c)) + " ft, left " + fmt(residual(c)) + " ft, elevator saturated " +
         fmt(100.0 * input(c, 0).saturation_fraction, 2) + "%";
}

std::vector<ClaimRow> evaluate(const Reproduction& r) {
  std::vector<ClaimRow> rows;
  const auto& ex1 = find(r, "ex1");
  const auto& ex1_d0 = find(r, "ex1_delta0");
  const auto& ex1_lin = find(r, "ex1_linear");
  {
    const double t = ex1.result.metrics.reaching_time.value_or(INFINITY);
    const double t0 = ex1_d0.result.metrics.reaching_time.value_or(INFINITY);
    rows.push_back({"Ex. 1", "sliding mode reached at about t = 0.75 s",
                    "t = " + fmt(t) + " s with delta = 0.5, " + fmt(t0) +
                        " s with delta = 0 (|s| <= 1% of its peak from then on)",
                    std::abs(t - 0.75) <= 0.25,
                    "cannot hold at rho = 1: s(0) = G x(0) has |s| near 10 (the printed M gives "
                    "the same size), and s' = -s - rho sgn s from 9.5 needs ln(1 + 9.5) = 2.35 s "
                    "to reach 0 in the elevator channel"});
  }
  {
    const double d0 = ex1_d0.result.metrics.sliding.at(0).sign_switch_rate;
    const double d5 = ex1.result.metrics.sliding.at(0).sign_switch_rate;
    const double tv0 = input(ex1_d0, 1).total_variation_rate;
    const double tv5 = input(ex1, 1).total_variation_rate;
    rows.push_back({"Ex. 1", "the discontinuous law chatters; smoothing (delta = 0.5) removes it",
                    "after reaching, s1 sign switches " + fmt(d0) + "/s -> " + fmt(d5) +
                        "/s; throttle command total variation " + fmt(tv0) + "/s -> " + fmt(tv5) +
                        "/s",
                    d0 > 10.0 && d5 < 0.1 * d0 && tv5 < 0.1 * tv0, ""});
  }
  {
    const double nl = reaching_at(ex1_d0, 1e-3) - reaching_at(ex1_d0, 1e-2);
    const double lin = reaching_at(ex1_lin, 1e-3) - reaching_at(ex1_lin, 1e-2);
    const auto delay = [](double d) {
      return std::isfinite(d) ? fmt(d) + " s" : std::string("more than the whole run");
    };
    rows.push_back({"Ex. 1", "with the linear part alone the state converges only asymptotically",
                    "shrinking the reaching band from 1% to 0.1% of |s|max delays reaching by " +
                        delay(lin) + " with rho = 0 (exponential), by " + delay(nl) +
                        " with the discontinuous law (finite time)",
                    lin > 1.0 && nl < 0.2 * lin, ""});
  }
  const auto& ex2 = find(r, "ex2");
  const auto& ex2p = find(r, "ex2_printed");
  rows.push_back({"Ex. 2", "altitude error within 50 ft",
                  "max |h - h_c| " + fmt(tracking_max(ex2), 4) + " ft; printed gains " +
                      fmt(tracking_max(ex2p), 4) + " ft",
                  tracking_max(ex2) <= 50.0,
                  "the printed gains give 55.02 ft under the exact conventions of the reference "
                  "simulation (an independent NumPy loop agrees); the printed matrices are not "
                  "self-consistent"});
  rows.push_back({"Ex. 2", "speed within +-10 ft/s (Mach change under 1%)",
                  "max |u| " + fmt(state_max(ex2, "u")) + " ft/s; printed gains " +
                      fmt(state_max(ex2p, "u")) + " ft/s",
                  state_max(ex2, "u") <= 10.0, ""});
  rows.push_back(
      {"Ex. 2", "throttle under 30% of full power",
       "max |dTH| " + fmt(state_max(ex2, "dTH")) + "; printed gains " + fmt(state_max(ex2p, "dTH")),
       state_max(ex2, "dTH") <= 0.3,
       "the paper does not give the throttle's scale; dTH is read as a fraction of "
       "full power, and both designs exceed 0.3 at the start of the climb"});
  {
    const bool start = elevator_saturated_within(ex2, 0.0, 1.0);
    const bool hold = elevator_saturated_within(ex2, 4.0, 5.0);
    rows.push_back({"Ex. 2", "the elevator saturates when the command changes slope",
                    std::string("saturated near t = 0: ") + (start ? "yes" : "no") +
                        ", near t = 4 s: " + (hold ? "yes" : "no") + "; " +
                        fmt(100.0 * input(ex2, 0).saturation_fraction, 2) + "% of the run",
                    start && hold, ""});
  }
  const auto& dA = find(r, "ex3_dA");
  const auto& dAp = find(r, "ex3_dA_printed");
  rows.push_back(
      {"Ex. 3", "A_LO +50%, Lambda3* = diag(-5, -5): maximum error about 70 ft",
       "max |e| " + fmt(tracking_max(dA)) + " ft; printed gains " + fmt(tracking_max(dAp)) + " ft",
       std::abs(tracking_max(dA) - 70.0) <= 0.2 * 70.0,
       "the perturbation is unmatched (it acts on the airframe, the inputs on the "
       "actuators), so the unit-vector term cannot cancel it; the elevator saturates "
       "most of the run"});
  const auto& b25 = find(r, "ex3_dB25");
  const auto& b25p = find(r, "ex3_dB25_printed");
  rows.push_back({"Ex. 3", "B_LO -25% is handled",
                  verdict(b25) + "; printed gains: " + verdict(b25p), settles(b25), ""});
  const auto& b50 = find(r, "ex3_dB50");
  const auto& b50p = find(r, "ex3_dB50_printed");
  rows.push_back({"Ex. 3", "B_LO -50% goes unstable",
                  verdict(b50) + "; printed gains: " + verdict(b50p), !settles(b50),
                  "with the elevator saturated the loop falls into a sustained oscillation (a "
                  "limit cycle) rather than diverging"});
  const auto& a0 = find(r, "ex3_act_nominal");
  const auto& a50 = find(r, "ex3_act50");
  const auto& a50p = find(r, "ex3_act50_printed");
  rows.push_back({"Ex. 3", "elevator actuator 50% slower: no loss of performance",
                  "max |e| " + fmt(tracking_max(a50)) + " ft against " + fmt(tracking_max(a0)) +
                      " ft with the nominal actuator; " + verdict(a50) +
                      "; printed gains: " + verdict(a50p),
                  settles(a50) && tracking_max(a50) <= 1.1 * tracking_max(a0), ""});
  const auto& a75 = find(r, "ex3_act75");
  const auto& a75p = find(r, "ex3_act75_printed");
  rows.push_back({"Ex. 3", "elevator actuator 75% slower: unstable, elevator fully saturated",
                  verdict(a75) + "; printed gains: " + verdict(a75p),
                  !settles(a75) && input(a75, 0).saturation_fraction > 0.5, ""});
  return rows;
}

}  // namespace

std::size_t case_count() {
  return case_specs().size();
}

Reproduction reproduce(const PluginSearchPath& path, output::Progress* progress) {
  Reproduction r;
  const auto& examples = generated::paper_examples();
  for (const CaseSpec& spec : case_specs()) {
    if (progress != nullptr) progress->update(r.cases.size(), 0.0, spec.id);
    ReproductionCase c;
    c.id = spec.id;
    c.description = spec.description;
    c.example = spec.example;
    c.overrides = spec.overrides;
    const auto text = examples.find(spec.example);
    if (text == examples.end()) throw Error("reproduce: example '" + c.example + "' is missing");
    Config config = Config::from_string(text->second, "<example " + c.example + ">", ".");
    // The paper judges its cases by eye: settled within 5% of the 200 ft climb.
    config.apply_override("settling.error_band=" + format_number(kErrorBand));
    // The metrics see every 1 ms step; the log, which only the figures read, every 5 ms.
    config.apply_override("simulation.output_every=5");
    for (const std::string& o : spec.overrides) config.apply_override(o);
    c.job = prepare_simulation(config, path);
    c.job.title = "Thukral & Innocenti, " + c.description;
    c.result = run_simulation(c.job);
    r.cases.push_back(std::move(c));
  }
  r.claims = evaluate(r);
  return r;
}

void print_claims(std::ostream& out, const Reproduction& r) {
  out << "Thukral & Innocenti, claims of the paper against smc (" << r.cases.size()
      << " simulations: RK4, 1 ms, zero-order hold)\n\n";
  for (const ClaimRow& row : r.claims) {
    out << (row.holds ? "  holds   " : "  differs ") << row.example << "  " << row.claim << "\n"
        << "          measured: " << row.measured << "\n";
    if (!row.holds && !row.note.empty()) out << "          why: " << row.note << "\n";
  }
  std::size_t holds = 0;
  for (const ClaimRow& row : r.claims) holds += row.holds ? 1 : 0;
  out << "\n" << holds << " of " << r.claims.size() << " claims hold for smc's own design.\n";
}

std::string claims_markdown(const Reproduction& r) {
  const auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  std::ostringstream out;
  out << "| Example | Paper claims | smc measures | Holds | Why it differs |\n"
      << "|---|---|---|---|---|\n";
  for (const ClaimRow& row : r.claims) {
    out << "| " << row.example << " | " << cell(row.claim) << " | " << cell(row.measured) << " | "
        << (row.holds ? "yes" : "no") << " | " << (row.holds ? "" : cell(row.note)) << " |\n";
  }
  return out.str();
}

nlohmann::json reproduction_json(const Reproduction& r) {
  nlohmann::json j;
  j["claims"] = nlohmann::json::array();
  for (const ClaimRow& row : r.claims) {
    j["claims"].push_back({{"example", row.example},
                           {"claim", row.claim},
                           {"measured", row.measured},
                           {"holds", row.holds},
                           {"note", row.note}});
  }
  j["cases"] = nlohmann::json::object();
  for (const ReproductionCase& c : r.cases) {
    // The parameters of the truth flown (the design is always on the nominal model).
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, value] : c.job.truth.plant->parameter_values().values()) {
      params[name] = output::parameter_json(value);
    }
    j["cases"][c.id] = {
        {"description", c.description}, {"title", c.job.title},
        {"parameters", params},         {"example", c.example},
        {"overrides", c.overrides},     {"verdict", report::verdict_json(judge(c.job, c.result))},
        {"message", c.result.message},  {"metrics", report::metrics_json(c.result.metrics)}};
  }
  return j;
}

}  // namespace smc::paper
