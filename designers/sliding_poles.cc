// Not in a designer's folder: designers/CMakeLists.txt adds it by name, since every
// designers/*/*.cc is a designer component.
#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/designers/sliding_poles.h>
#include <string>
#include <vector>

namespace smc::designer {

ParameterSpec poles_parameter() {
  return {"poles",
          ParameterKind::kComplexVector,
          "the n - m sliding poles, each with a negative real part: a real number, or "
          "[re, im] for the pair re ± j·im",
          "1/s",
          std::nullopt,
          {}};
}

void check_finite_poles(const Eigen::VectorXcd& poles, const std::string& designer) {
  if (!poles.allFinite()) throw ParameterError(designer, "poles", "has NaN or infinite entries");
}

void check_stable_pole(std::complex<double> pole, const std::string& designer) {
  if (!(pole.real() < 0.0)) {
    throw ParameterError(designer, "poles",
                         "pole " + format_complex(pole) +
                             " is not in the open left half plane; the sliding motion must be "
                             "stable, so every sliding pole needs a negative real part");
  }
}

void check_regular_form(const linalg::RegularForm& rf, const std::string& designer) {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  const Eigen::Index r = n - m;
  if (rf.A11.rows() != r || rf.A11.cols() != r || rf.A12.rows() != r || rf.A12.cols() != m) {
    throw InvalidArgument(designer + ": the regular form is inconsistent: A11 is " +
                          std::to_string(rf.A11.rows()) + "x" + std::to_string(rf.A11.cols()) +
                          " and A12 is " + std::to_string(rf.A12.rows()) + "x" +
                          std::to_string(rf.A12.cols()) + " for n = " + std::to_string(n) +
                          ", m = " + std::to_string(m));
  }
}

void check_pole_count(const Eigen::VectorXcd& poles, const linalg::RegularForm& rf,
                      const std::string& designer) {
  const Eigen::Index n = rf.n();
  const Eigen::Index m = rf.m();
  if (poles.size() != n - m) {
    throw ParameterError(designer, "poles",
                         "the plant has n - m = " + std::to_string(n - m) + " sliding poles (n = " +
                             std::to_string(n) + ", m = " + std::to_string(m) + "), but " +
                             std::to_string(poles.size()) + " were given");
  }
}

Eigen::VectorXcd sliding_poles_of(const Eigen::VectorXcd& given, Eigen::Index want,
                                  const std::string& designer) {
  std::vector<std::complex<double>> poles;
  for (const std::complex<double>& z : given) {
    poles.push_back(z);
    if (z.imag() != 0.0) poles.push_back(std::conj(z));
  }
  if (static_cast<Eigen::Index>(poles.size()) != want) {
    throw ParameterError(designer, "poles",
                         "must give n - m = " + std::to_string(want) +
                             " sliding poles (a [re, im] entry counts as two), got " +
                             std::to_string(poles.size()));
  }
  return Eigen::Map<const Eigen::VectorXcd>(poles.data(), want);
}

}  // namespace smc::designer
