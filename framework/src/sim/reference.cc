#include <smc/error.h>
#include <smc/format.h>
#include <smc/reference.h>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace smc {

namespace {

void finite(double v, const char* what) {
  if (!std::isfinite(v)) throw InvalidArgument(std::string(what) + " must be finite");
}

class Step final : public Reference {
 public:
  Step(double amplitude, double start) : amplitude_(amplitude), start_(start) {}
  std::string name() const override { return "step"; }
  double value(double t) const override { return t >= start_ ? amplitude_ : 0.0; }

 private:
  double amplitude_;
  double start_;
};

class RampHold final : public Reference {
 public:
  RampHold(double rate, double hold_after) : rate_(rate), hold_after_(hold_after) {}
  std::string name() const override { return "ramp_hold"; }
  double value(double t) const override { return rate_ * std::clamp(t, 0.0, hold_after_); }

 private:
  double rate_;
  double hold_after_;
};

class Sine final : public Reference {
 public:
  Sine(double amplitude, double frequency, double phase, double offset)
      : amplitude_(amplitude),
        omega_(2.0 * std::numbers::pi * frequency),
        phase_(phase),
        offset_(offset) {}
  std::string name() const override { return "sine"; }
  double value(double t) const override {
    return offset_ + amplitude_ * std::sin(omega_ * t + phase_);
  }

 private:
  double amplitude_;
  double omega_;
  double phase_;
  double offset_;
};

class Table final : public Reference {
 public:
  Table(std::vector<double> times, std::vector<double> values)
      : times_(std::move(times)), values_(std::move(values)) {}
  std::string name() const override { return "table"; }
  double value(double t) const override {
    if (t <= times_.front()) return values_.front();
    if (t >= times_.back()) return values_.back();
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - times_.begin());
    const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
    return values_[i - 1] + w * (values_[i] - values_[i - 1]);
  }

 private:
  std::vector<double> times_;
  std::vector<double> values_;
};

}  // namespace

std::unique_ptr<Reference> make_step_reference(double amplitude, double start) {
  finite(amplitude, "step: value");
  finite(start, "step: start");
  if (start < 0.0) throw InvalidArgument("step: start must be >= 0");
  return std::make_unique<Step>(amplitude, start);
}

std::unique_ptr<Reference> make_ramp_hold_reference(double rate, double hold_after) {
  finite(rate, "ramp_hold: rate");
  finite(hold_after, "ramp_hold: hold_after");
  if (hold_after < 0.0) throw InvalidArgument("ramp_hold: hold_after must be >= 0");
  return std::make_unique<RampHold>(rate, hold_after);
}

std::unique_ptr<Reference> make_sine_reference(double amplitude, double frequency_hz,
                                               double phase_rad, double offset) {
  finite(amplitude, "sine: amplitude");
  finite(frequency_hz, "sine: frequency_hz");
  finite(phase_rad, "sine: phase");
  finite(offset, "sine: offset");
  if (frequency_hz < 0.0) throw InvalidArgument("sine: frequency_hz must be >= 0");
  return std::make_unique<Sine>(amplitude, frequency_hz, phase_rad, offset);
}

std::unique_ptr<Reference> make_table_reference(std::vector<double> times,
                                                std::vector<double> values) {
  if (times.empty()) throw InvalidArgument("table: give at least one (time, value) point");
  if (times.size() != values.size()) {
    throw InvalidArgument("table: " + std::to_string(times.size()) + " times but " +
                          std::to_string(values.size()) + " values; give one value per time");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    finite(times[i], "table: every time");
    finite(values[i], "table: every value");
    if (i > 0 && !(times[i] > times[i - 1])) {
      throw InvalidArgument("table: times must increase strictly; time " + std::to_string(i + 1) +
                            " (" + format_number(times[i]) + ") is not after time " +
                            std::to_string(i) + " (" + std::to_string(times[i - 1]) + ")");
    }
  }
  return std::make_unique<Table>(std::move(times), std::move(values));
}

}  // namespace smc
