#include <smc/report/operating_report.h>

#include <smc/base/format.h>
#include <smc/linalg/real_schur.h>
#include <smc/linalg/schur.h>
#include <iomanip>

#include <smc/output/json_values.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

namespace {

nlohmann::json by_name(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  nlohmann::json j = nlohmann::json::object();
  for (Eigen::Index i = 0; i < v.size(); ++i) j[names.at(static_cast<std::size_t>(i))] = v(i);
  return j;
}

std::string unit(const std::vector<std::string>& units, std::size_t i) {
  return i < units.size() && !units[i].empty() ? " " + units[i] : "";
}

std::string numbers(const Eigen::VectorXd& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_number(v(i), 5);
  return out;
}

bool is_free(const OperatingModel& op, const std::string& name) {
  if (!op.trim) return false;
  for (const std::string& f : op.trim->free)
    if (f == name) return true;
  return false;
}

}  // namespace

void print_matrix(std::ostream& out, const std::string& title, const Eigen::MatrixXd& M,
                  const std::vector<std::string>& rows, const std::vector<std::string>& cols) {
  constexpr int kWidth = 12;
  out << "  " << title << ":\n      " << std::setw(10) << "";
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    out << std::setw(kWidth) << (static_cast<std::size_t>(j) < cols.size() ? cols[j] : "");
  }
  out << "\n";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    out << "      " << std::setw(10) << std::left
        << (static_cast<std::size_t>(i) < rows.size() ? rows[i] : "") << std::right;
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      out << std::setw(kWidth) << format_number(M(i, j), 5);
    out << "\n";
  }
}

nlohmann::json operating_point_json(const OperatingModel& operating, const PlantInfo& info) {
  nlohmann::json j = {{"x", by_name(operating.point.x, info.state_names)},
                      {"u", by_name(operating.point.u, info.input_names)},
                      {"trimmed", operating.trim.has_value()}};
  if (operating.trim) {
    const TrimResult& t = *operating.trim;
    j["free"] = t.free;
    j["residual"] = by_name(t.residual, info.state_names);
    j["residual_norm"] = t.residual_norm;
    j["tolerance"] = t.tolerance;
    j["evaluations"] = t.iterations;
  }
  return j;
}

void print_operating_point(std::ostream& out, const OperatingModel& operating,
                           const PlantInfo& info) {
  // A value the trim held is printed as given (every digit that reads back to it); a trimmed
  // one to 10 digits.
  const auto line = [&](const std::string& name, double value, const std::string& u) {
    const bool trimmed = is_free(operating, name);
    std::string text;
    if (operating.trim && !trimmed) {
      append_round_trip(text, value);
    } else {
      text = format_number(value, 10);
    }
    out << "  " << std::left << std::setw(14) << name << std::right << std::setw(14) << text << u
        << (trimmed ? "   (trimmed)" : "") << "\n";
  };
  for (std::size_t i = 0; i < info.state_names.size(); ++i) {
    line(info.state_names[i], operating.point.x(static_cast<Eigen::Index>(i)),
         unit(info.state_units, i));
  }
  for (std::size_t j = 0; j < info.input_names.size(); ++j) {
    line(info.input_names[j], operating.point.u(static_cast<Eigen::Index>(j)),
         unit(info.input_units, j));
  }
  if (operating.trim) {
    out << "  residual      max |f| = " << format_number(operating.trim->residual_norm, 3)
        << " (accepted below " << format_number(operating.trim->tolerance, 3) << ", "
        << operating.trim->iterations << " evaluations of f)\n";
  }
}

nlohmann::json schedule_json(const std::vector<ScheduledDesign>& points,
                             const std::vector<std::string>& warnings, const std::string& variable,
                             const PlantInfo& info) {
  nlohmann::json list = nlohmann::json::array();
  for (const ScheduledDesign& p : points) {
    nlohmann::json j = {{"sigma", p.sigma},
                        {"operating_point", operating_point_json(p.point, info)},
                        {"G", matrix_json(p.design.surface.G)},
                        {"L", matrix_json(p.design.L)},
                        {"sliding_poles", poles_json(p.design.surface.sliding_poles)},
                        {"closed_loop_poles_linear", poles_json(p.design.closed_loop_poles)}};
    if (p.design.feedforward) j["F"] = matrix_json(p.design.feedforward->F);
    list.push_back(std::move(j));
  }
  return {{"variable", variable}, {"points", list}, {"warnings", warnings}};
}

void print_schedule(std::ostream& out, const std::vector<ScheduledDesign>& points,
                    const std::vector<std::string>& warnings, const std::string& variable,
                    const PlantInfo& info) {
  const auto inputs = [&](const ScheduledDesign& p) {
    std::string text;
    for (std::size_t j = 0; j < info.input_names.size(); ++j) {
      text += (j ? ", " : "") + info.input_names[j] + " = " +
              format_number(p.point.point.u(static_cast<Eigen::Index>(j)), 5);
    }
    return text;
  };
  out << "\nSchedule   " << points.size() << " design points on " << variable
      << ", gains interpolated linearly between them and held outside\n";
  for (const ScheduledDesign& p : points) {
    out << "  " << variable << " = " << format_number(p.sigma) << ": " << inputs(p)
        << ", sliding poles " << format_complex_list(p.design.surface.sliding_poles, 4) << ", G = ["
        << numbers(p.design.surface.G.row(0).transpose())
        << (p.design.surface.G.rows() > 1 ? "; ..." : "") << "], L = ["
        << numbers(p.design.L.row(0).transpose()) << (p.design.L.rows() > 1 ? "; ..." : "")
        << "]\n";
  }
  for (const std::string& w : warnings) out << "  WARNING: " << w << "\n";
}

void print_trim(std::ostream& out, const OperatingModel& operating, const PlantInfo& info) {
  out << (operating.trim ? "Trimmed point" : "Operating point (the plant's own; no [plant.trim])")
      << " of " << info.name << "\n";
  print_operating_point(out, operating, info);
  out << "\nLinear model there (x~ = x - x_op, u~ = u - u_op)\n";
  print_matrix(out, "A", operating.model.A, info.state_names, info.state_names);
  print_matrix(out, "B", operating.model.B, info.state_names, info.input_names);
  out << "  eigenvalues of A  "
      << format_complex_list(linalg::sorted_by_real_part(linalg::eigenvalues(operating.model.A)))
      << "\n";
}

nlohmann::json trim_json(const OperatingModel& operating, const PlantInfo& info) {
  nlohmann::json j = operating_point_json(operating, info);
  j["plant"] = info.name;
  j["A"] = matrix_json(operating.model.A);
  j["B"] = matrix_json(operating.model.B);
  j["eigenvalues"] =
      poles_json(linalg::sorted_by_real_part(linalg::eigenvalues(operating.model.A)));
  return j;
}

void print_trim_job(std::ostream& out, const compose::TrimJob& job) {
  for (std::size_t k = 0; k < job.conditions.size(); ++k) {
    if (k > 0) out << "\n";
    out << job.conditions[k].title << ": ";
    print_trim(out, job.conditions[k].point, job.plant.info);
  }
}

nlohmann::json trim_job_json(const compose::TrimJob& job) {
  nlohmann::json list = nlohmann::json::array();
  for (const compose::TrimCondition& c : job.conditions) {
    nlohmann::json j = trim_json(c.point, job.plant.info);
    j["condition"] = c.title;
    list.push_back(std::move(j));
  }
  return list.size() == 1 ? list.front() : list;
}

}  // namespace smc::report
