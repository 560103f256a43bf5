#pragma once
// Reading matrices from the reference JSON files (arrays of rows, or flat lists as columns).

#include <Eigen/Core>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace smc::test {

inline nlohmann::json load_json(const std::string& file) {
  std::ifstream in(std::string(SMC_TEST_DATA_DIR) + "/" + file);
  if (!in) throw std::runtime_error("cannot open test data " + file);
  return nlohmann::json::parse(in);
}

// [[..],[..]] → rows; [a, b, c] → a column vector.
inline Eigen::MatrixXd to_matrix(const nlohmann::json& j) {
  if (j.empty()) return {};
  if (!j[0].is_array()) {
    Eigen::MatrixXd v(static_cast<Eigen::Index>(j.size()), 1);
    for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i), 0) = j[i];
    return v;
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    for (std::size_t k = 0; k < j[i].size(); ++k) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k];
    }
  }
  return m;
}

// [[re, im], ...] → complex vector.
inline Eigen::VectorXcd to_poles(const nlohmann::json& j) {
  Eigen::VectorXcd p(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    p(static_cast<Eigen::Index>(i)) = {j[i][0].get<double>(), j[i][1].get<double>()};
  }
  return p;
}

// max |a − b| / max(|b|_max, floor): relative to the reference's scale.
inline double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1e-300) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

}  // namespace smc::test
