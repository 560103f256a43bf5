#include <smc/output/json_values.h>

#include <sstream>

namespace smc::output {

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json poles_json(const Eigen::VectorXcd& poles) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    rows.push_back({poles(i).real(), poles(i).imag()});
  }
  return rows;
}

nlohmann::json parameter_json(const ParameterValue& value) {
  if (const double* d = std::get_if<double>(&value)) return *d;
  if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) {
    return std::vector<double>(v->data(), v->data() + v->size());
  }
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) return matrix_json(*m);
  if (const auto* c = std::get_if<Eigen::VectorXcd>(&value)) return poles_json(*c);
  return std::get<std::vector<std::string>>(value);
}

nlohmann::json table_json(const toml::table& table) {
  std::ostringstream out;
  out << toml::json_formatter{table};
  return nlohmann::json::parse(out.str());
}

nlohmann::json parameter_spec_json(const ParameterSpec& p) {
  nlohmann::json accepts = nlohmann::json::array({to_string(p.kind)});
  for (ParameterKind k : p.also_accepts) accepts.push_back(to_string(k));
  return {{"name", p.name},
          {"kind", to_string(p.kind)},
          {"accepts", accepts},
          {"unit", p.unit},
          {"description", p.description},
          {"default", p.default_value ? parameter_json(*p.default_value) : nlohmann::json()},
          {"required", !p.default_value && !p.optional}};
}

}  // namespace smc::output
