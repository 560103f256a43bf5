// The compiled step as a Controller, and the back-to-back comparison with the library's.

#include <smc/base/error.h>
#include <smc/codegen/sil.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sil_code.h"

namespace smc::codegen {

namespace {

class GeneratedController final : public Controller {
 public:
  explicit GeneratedController(std::shared_ptr<const CompiledCode> code)
      : code_(std::move(code)),
        // max_align_t storage: the state struct holds doubles.
        state_((code_->state_size() + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)),
        r_(static_cast<std::size_t>(std::max<Eigen::Index>(code_->folder().p, 1)), 0.0),
        y_(Eigen::VectorXd::Zero(code_->folder().q)) {
    code_->init(state_.data());
  }
  Eigen::Index num_states() const override { return code_->folder().n; }
  Eigen::Index num_inputs() const override { return code_->folder().m; }
  Eigen::Index num_commands() const override { return code_->folder().p; }
  Eigen::Index num_sliding() const override { return code_->folder().ns; }
  std::string describe() const override {
    return "generated C (" + std::string(to_string(code_->folder().real)) + ") from " +
           code_->folder().dir.string();
  }
  // An output-feedback folder estimates the state itself, from the loop's reading.
  void bind_sensors(const Eigen::MatrixXd& C) override {
    const GeneratedFolder& f = code_->folder();
    if (f.q > 0 && C.rows() != f.q) {
      throw CodegenError(CodegenError::Kind::kBadDirectory,
                         "the generated controller in " + f.dir.string() + " reads " +
                             std::to_string(f.q) + " measured outputs, this loop " +
                             (C.size() == 0 ? std::string("feeds back the full state")
                                            : "measures " + std::to_string(C.rows())) +
                             ": regenerate it from this configuration");
    }
  }
  void sensed(const Eigen::Ref<const Eigen::VectorXd>& y) override {
    if (y_.size() == y.size()) y_ = y;
  }
  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double /*Ts*/,
              Eigen::Ref<Eigen::VectorXd> u, Eigen::Ref<Eigen::VectorXd> s) override {
    const double* rp = r.size() > 0 ? r.data() : r_.data();
    const double* in = code_->folder().q > 0 ? y_.data() : x.data();
    last_code_ = code_->step(state_.data(), in, rp, u.data(), s.data());
    if (last_code_ != 0) ++faults_;
  }
  void reset() override {
    code_->init(state_.data());
    faults_ = 0;
  }
  int last_code() const { return last_code_; }
  long long faults() const { return faults_; }

 private:
  std::shared_ptr<const CompiledCode> code_;
  std::vector<std::max_align_t> state_;
  std::vector<double> r_;
  Eigen::VectorXd y_;  // Output feedback: the sensors' last reading (q).
  int last_code_ = 0;
  long long faults_ = 0;
};

class BackToBack final : public Controller {
 public:
  BackToBack(std::unique_ptr<Controller> generated, std::unique_ptr<Controller> library,
             Eigen::VectorXd u_min, Eigen::VectorXd u_max, std::shared_ptr<BackToBackReport> report,
             bool single)
      : generated_(std::move(generated)),
        library_(std::move(library)),
        u_min_(std::move(u_min)),
        u_max_(std::move(u_max)),
        report_(std::move(report)),
        u_(library_->num_inputs()),
        s_(library_->num_sliding()),
        x_(library_->num_states()),
        r_(library_->num_commands()),
        single_(single) {
    clear();
  }
  Eigen::Index num_states() const override { return generated_->num_states(); }
  Eigen::Index num_inputs() const override { return generated_->num_inputs(); }
  Eigen::Index num_commands() const override { return generated_->num_commands(); }
  Eigen::Index num_sliding() const override { return generated_->num_sliding(); }
  std::string describe() const override {
    return generated_->describe() + ", back to back with the library's " + library_->describe();
  }
  void bind_sensors(const Eigen::MatrixXd& C) override {
    generated_->bind_sensors(C);
    library_->bind_sensors(C);
  }
  void sensed(const Eigen::Ref<const Eigen::VectorXd>& y) override {
    generated_->sensed(y);
    library_->sensed(y);
  }
  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    // The library sees what the step sees: in single precision, x and r rounded to float.
    const Eigen::Ref<const Eigen::VectorXd>* xs = &x;
    const Eigen::Ref<const Eigen::VectorXd>* rs = &r;
    Eigen::Ref<const Eigen::VectorXd> xf(x_), rf(r_);
    if (single_) {
      x_ = x.cast<float>().cast<double>();
      r_ = r.cast<float>().cast<double>();
      xs = &xf;
      rs = &rf;
    }
    library_->sample(*xs, *rs, Ts, u_, s_);
    generated_->sample(x, r, Ts, u, s);
    const bool finite = x.allFinite() && r.allFinite();
    ++report_->samples;
    if (!finite || !u_.allFinite()) {
      ++report_->faults;
      return;
    }
    // A sample where the two put the state on different sides of a switching surface: the
    // discontinuous terms then differ by design, whatever the precision.
    for (Eigen::Index i = 0; i < s.size() && i < s_.size(); ++i) {
      if ((s(i) > 0.0 && s_(i) < 0.0) || (s(i) < 0.0 && s_(i) > 0.0)) {
        ++report_->sides_differ;
        return;
      }
    }
    for (Eigen::Index j = 0; j < u_.size(); ++j) {
      const double clamped = std::clamp(u_(j), u_min_(j), u_max_(j));
      report_->peak(j) = std::max(report_->peak(j), std::abs(clamped));
      report_->max_abs(j) = std::max(report_->max_abs(j), std::abs(u(j) - clamped));
    }
  }
  void reset() override {
    generated_->reset();
    library_->reset();
    clear();
  }

 private:
  void clear() {
    report_->samples = 0;
    report_->faults = 0;
    report_->sides_differ = 0;
    report_->max_abs = Eigen::VectorXd::Zero(u_.size());
    report_->peak = Eigen::VectorXd::Zero(u_.size());
  }
  std::unique_ptr<Controller> generated_, library_;
  Eigen::VectorXd u_min_, u_max_;
  std::shared_ptr<BackToBackReport> report_;
  Eigen::VectorXd u_, s_, x_, r_;
  bool single_;
};

}  // namespace

const GeneratedFolder& folder_of(const CompiledCode& code) {
  return code.folder();
}

Eigen::VectorXd BackToBackReport::relative() const {
  Eigen::VectorXd rel = max_abs;
  for (Eigen::Index j = 0; j < rel.size(); ++j) {
    if (peak(j) > 0.0) rel(j) = max_abs(j) / peak(j);
  }
  return rel;
}

double BackToBackReport::worst_relative() const {
  const Eigen::VectorXd rel = relative();
  return rel.size() > 0 ? rel.maxCoeff() : 0.0;
}

std::unique_ptr<Controller> make_generated_controller(std::shared_ptr<const CompiledCode> code) {
  if (!code) throw InvalidArgument("generated controller: no compiled code");
  return std::make_unique<GeneratedController>(std::move(code));
}

std::unique_ptr<Controller> make_back_to_back(std::unique_ptr<Controller> generated,
                                              std::unique_ptr<Controller> library,
                                              Eigen::VectorXd u_min, Eigen::VectorXd u_max,
                                              std::shared_ptr<BackToBackReport> report,
                                              bool single) {
  if (!generated || !library || !report) {
    throw InvalidArgument("back to back: a controller or the report is missing");
  }
  if (generated->num_states() != library->num_states() ||
      generated->num_inputs() != library->num_inputs() ||
      generated->num_commands() != library->num_commands()) {
    throw CodegenError(CodegenError::Kind::kBadDirectory,
                       "the generated controller's sizes differ from the configuration's: "
                       "regenerate it from this configuration");
  }
  const Eigen::Index m = library->num_inputs();
  if (u_min.size() != m || u_max.size() != m) {
    throw InvalidArgument("back to back: the input limits need one entry per input");
  }
  return std::make_unique<BackToBack>(std::move(generated), std::move(library), std::move(u_min),
                                      std::move(u_max), std::move(report), single);
}

}  // namespace smc::codegen
