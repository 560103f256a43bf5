#include <smc/error.h>
#include <smc/format.h>
#include <smc/smoothing.h>
#include <algorithm>
#include <cmath>

namespace smc {

namespace {

double sgn(double v) {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

void check_width(double w, const char* what, bool zero_ok) {
  if (!std::isfinite(w) || w < 0.0 || (!zero_ok && w == 0.0)) {
    throw InvalidArgument(std::string(what) + " must be " + (zero_ok ? ">= 0" : "> 0") +
                          " and finite, got " + format_number(w));
  }
}

class NoSmoothing final : public Smoothing {
 public:
  std::string name() const override { return "none"; }
  double width() const override { return 0.0; }
  double unit_gain(double norm) const override { return norm > 0.0 ? 1.0 / norm : 0.0; }
  double sign(double v) const override { return sgn(v); }
};

class UnitVectorDelta final : public Smoothing {
 public:
  explicit UnitVectorDelta(double delta) : delta_(delta) {}
  std::string name() const override { return "unit_vector_delta"; }
  double width() const override { return delta_; }
  // 0 at norm 0: the vector it scales is then 0, and 0·(1/δ) must not become 0·inf.
  double unit_gain(double norm) const override { return norm > 0.0 ? 1.0 / (norm + delta_) : 0.0; }
  double sign(double v) const override {
    const double d = std::abs(v) + delta_;
    return d > 0.0 ? v / d : 0.0;
  }

 private:
  double delta_;
};

class Saturation final : public Smoothing {
 public:
  explicit Saturation(double phi) : phi_(phi) {}
  std::string name() const override { return "saturation"; }
  double width() const override { return phi_; }
  double unit_gain(double norm) const override {
    return norm > 0.0 ? 1.0 / std::max(norm, phi_) : 0.0;
  }
  double sign(double v) const override { return std::clamp(v / phi_, -1.0, 1.0); }

 private:
  double phi_;
};

class Tanh final : public Smoothing {
 public:
  explicit Tanh(double epsilon) : epsilon_(epsilon) {}
  std::string name() const override { return "tanh"; }
  double width() const override { return epsilon_; }
  double unit_gain(double norm) const override {
    // tanh(r/ε)/r → 1/ε as r → 0; use the series below 1e-4 ε to avoid 0/0.
    if (!(norm > 0.0)) return 0.0;
    const double r = norm / epsilon_;
    if (r < 1e-4) return (1.0 - r * r / 3.0) / epsilon_;
    return std::tanh(r) / norm;
  }
  double sign(double v) const override { return std::tanh(v / epsilon_); }

 private:
  double epsilon_;
};

}  // namespace

std::unique_ptr<Smoothing> make_no_smoothing() {
  return std::make_unique<NoSmoothing>();
}

std::unique_ptr<Smoothing> make_unit_vector_delta(double delta) {
  check_width(delta, "unit_vector_delta: delta", true);
  return std::make_unique<UnitVectorDelta>(delta);
}

std::unique_ptr<Smoothing> make_saturation(double phi) {
  check_width(phi, "saturation: the boundary-layer width", false);
  return std::make_unique<Saturation>(phi);
}

std::unique_ptr<Smoothing> make_tanh(double epsilon) {
  check_width(epsilon, "tanh: the width", false);
  return std::make_unique<Tanh>(epsilon);
}

}  // namespace smc
