// A configured job's controller through the code generator and back.

#include <smc/base/error.h>
#include <smc/base/hash.h>
#include <smc/compose/codegen_job.h>
#include <smc/compose/design_fingerprint.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::compose {

namespace {

// The library controller, recording its first samples: x (or, under output feedback, the y it
// is told of), r and u clamped to the limits. Under output feedback it also returns u clamped,
// so that the estimator of the flight predicts on the command the generated step keeps (the
// plant saturates it alike). With a `shadow` (full state, for a single-precision step) the
// commands recorded are the shadow's on x and r rounded to float, as the step receives them.
class Recorder final : public Controller {
 public:
  Recorder(std::unique_ptr<Controller> inner, std::size_t count, const Eigen::VectorXd& lo,
           const Eigen::VectorXd& hi, Eigen::Index q, codegen::TestVectors* out,
           std::unique_ptr<Controller> shadow)
      : inner_(std::move(inner)),
        shadow_(std::move(shadow)),
        count_(static_cast<Eigen::Index>(count)),
        lo_(lo),
        hi_(hi),
        out_(out),
        y_(Eigen::VectorXd::Zero(q)),
        u_(inner_->num_inputs()),
        s_(inner_->num_sliding()) {
    out_->x.resize(q > 0 ? 0 : count_, q > 0 ? 0 : inner_->num_states());
    out_->y.resize(q > 0 ? count_ : 0, q);
    out_->r.resize(count_, inner_->num_commands());
    out_->u.resize(count_, inner_->num_inputs());
  }
  Eigen::Index num_states() const override { return inner_->num_states(); }
  Eigen::Index num_inputs() const override { return inner_->num_inputs(); }
  Eigen::Index num_commands() const override { return inner_->num_commands(); }
  Eigen::Index num_sliding() const override { return inner_->num_sliding(); }
  std::string describe() const override { return inner_->describe(); }
  void bind_sensors(const Eigen::MatrixXd& C) override {
    inner_->bind_sensors(C);
    if (shadow_) shadow_->bind_sensors(C);
  }
  void sensed(const Eigen::Ref<const Eigen::VectorXd>& y) override {
    inner_->sensed(y);
    if (shadow_) shadow_->sensed(y);
    y_ = y;
  }
  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    inner_->sample(x, r, Ts, u, s);
    const bool of = y_.size() > 0;
    if (of) {
      for (Eigen::Index j = 0; j < u.size(); ++j) u(j) = std::clamp(u(j), lo_(j), hi_(j));
    }
    if (taken_ >= count_) return;
    u_ = u;
    if (of) {
      out_->y.row(taken_) = y_.transpose();
      if (r.size() > 0) out_->r.row(taken_) = r.transpose();
    } else if (shadow_) {
      const Eigen::VectorXd xf = x.cast<float>().cast<double>();
      const Eigen::VectorXd rf = r.cast<float>().cast<double>();
      shadow_->sample(xf, rf, Ts, u_, s_);
      out_->x.row(taken_) = xf.transpose();
      if (r.size() > 0) out_->r.row(taken_) = rf.transpose();
    } else {
      out_->x.row(taken_) = x.transpose();
      if (r.size() > 0) out_->r.row(taken_) = r.transpose();
    }
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      out_->u(taken_, j) = std::clamp(u_(j), lo_(j), hi_(j));
    }
    ++taken_;
    out_->count = taken_;
  }
  void reset() override {
    inner_->reset();
    if (shadow_) shadow_->reset();
    taken_ = 0;
    out_->count = 0;
  }

 private:
  std::unique_ptr<Controller> inner_, shadow_;
  Eigen::Index count_, taken_ = 0;
  Eigen::VectorXd lo_, hi_;
  codegen::TestVectors* out_;
  Eigen::VectorXd y_;  // Output feedback: the last reading (q); empty under full state.
  Eigen::VectorXd u_, s_;
};
// The library controller with its command clamped as the generated step clamps it.
class Clamped final : public Controller {
 public:
  Clamped(std::unique_ptr<Controller> inner, Eigen::VectorXd lo, Eigen::VectorXd hi)
      : inner_(std::move(inner)), lo_(std::move(lo)), hi_(std::move(hi)) {}
  Eigen::Index num_states() const override { return inner_->num_states(); }
  Eigen::Index num_inputs() const override { return inner_->num_inputs(); }
  Eigen::Index num_commands() const override { return inner_->num_commands(); }
  Eigen::Index num_sliding() const override { return inner_->num_sliding(); }
  std::string describe() const override { return inner_->describe() + ", clamped"; }
  void bind_sensors(const Eigen::MatrixXd& C) override { inner_->bind_sensors(C); }
  void sensed(const Eigen::Ref<const Eigen::VectorXd>& y) override { inner_->sensed(y); }
  void sample(const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& r, double Ts, Eigen::Ref<Eigen::VectorXd> u,
              Eigen::Ref<Eigen::VectorXd> s) override {
    inner_->sample(x, r, Ts, u, s);
    for (Eigen::Index j = 0; j < u.size(); ++j) u(j) = std::clamp(u(j), lo_(j), hi_(j));
  }
  void reset() override { inner_->reset(); }

 private:
  std::unique_ptr<Controller> inner_;
  Eigen::VectorXd lo_, hi_;
};

Eigen::VectorXd limit(const std::vector<double>& given, Eigen::Index m, double none) {
  Eigen::VectorXd v = Eigen::VectorXd::Constant(m, none);
  for (Eigen::Index j = 0; j < m && static_cast<std::size_t>(j) < given.size(); ++j) {
    const double g = given[static_cast<std::size_t>(j)];
    if (!std::isnan(g)) v(j) = g;
  }
  return v;
}

std::string config_hash(const SimulationJob& job) {
  ByteHash h;
  h.add(job.config.dump());
  return h.hex();
}

// Output feedback: the estimator's code model, checked against the job's sensors.
void estimator_spec(const SimulationJob& job, codegen::ControllerSpec& spec) {
  const Measurement& meas = job.options.measurement;
  const std::unique_ptr<Estimator> estimator = job.make_estimator();
  if (!estimator || !meas.active()) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       "codegen: an output-feedback job needs [measurement] and [estimator]");
  }
  spec.estimator = estimator->code_model();
  if (const std::string why = codegen::refusal(spec.estimator); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "codegen: this estimator cannot be generated: " + why);
  }
  spec.q = meas.C.rows();
  spec.output_names = meas.names;
  spec.estimator_description = estimator->describe();
  if (spec.estimator.kind == "linear_observer") {
    const Eigen::MatrixXd& C = spec.estimator.table("C");
    if (C.rows() != meas.C.rows() || C.cols() != meas.C.cols() || C != meas.C) {
      throw CodegenError(CodegenError::Kind::kBadOptions,
                         "codegen: the estimator's C is not the measurement's");
    }
    const double period =
        job.options.control_period > 0.0 ? job.options.control_period : job.options.dt;
    const double every = meas.period > 0.0 ? std::round(meas.period / period) : 1.0;
    if (spec.estimator.scalar("sensor_every") != every) {
      throw CodegenError(CodegenError::Kind::kBadOptions,
                         "codegen: the estimator's sensor period is not measurement.period");
    }
  }
}

}  // namespace

codegen::ControllerSpec codegen_spec(const SimulationJob& job, const std::string& config_name,
                                     const CodegenOptions& options) {
  const bool clamp = options.clamp;
  const Measurement& meas = job.options.measurement;
  std::unique_ptr<Controller> controller = job.make_controller();
  // What the sensors measure decides which tracked outputs integral action reads (as the
  // simulator binds them before a run).
  controller->bind_sensors(meas.C);
  codegen::ControllerSpec spec;
  spec.model = controller->code_model();
  if (const std::string why = codegen::refusal(spec.model); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "codegen: this controller cannot be generated: " + why);
  }
  if (job.make_estimator) estimator_spec(job, spec);
  if (job.options.control_delay > 0) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "codegen: simulation.control_delay is a property of the loop the generated "
                       "step runs in, not of the step: generate with control_delay = 0 and delay "
                       "its command in your loop");
  }
  const PlantInfo& info = job.plant.info;
  spec.estimate_start = job.options.x_op;
  spec.n = controller->num_states();
  spec.m = controller->num_inputs();
  spec.p = controller->num_commands();
  spec.ns = controller->num_sliding();
  spec.period = job.options.control_period > 0.0 ? job.options.control_period : job.options.dt;
  const double inf = std::numeric_limits<double>::infinity();
  spec.u_min =
      clamp ? limit(info.input_min, spec.m, -inf) : Eigen::VectorXd::Constant(spec.m, -inf);
  spec.u_max = clamp ? limit(info.input_max, spec.m, inf) : Eigen::VectorXd::Constant(spec.m, inf);
  if (static_cast<Eigen::Index>(job.references.size()) == spec.p &&
      spec.n == static_cast<Eigen::Index>(info.state_names.size())) {
    spec.tracked = Eigen::MatrixXd::Zero(spec.n, spec.p);
    for (Eigen::Index i = 0; i < spec.p; ++i) {
      spec.tracked(job.references[static_cast<std::size_t>(i)].state, i) = 1.0;
    }
  }
  spec.u_initial =
      job.options.u_op.size() == spec.m ? job.options.u_op : Eigen::VectorXd::Zero(spec.m);
  spec.state_names = info.state_names;
  spec.input_names = info.input_names;
  for (const TrackedReference& ref : job.references) {
    spec.command_names.push_back("r_" + info.state_names[static_cast<std::size_t>(ref.state)]);
  }
  spec.title = job.title;
  spec.config_name = config_name;
  spec.config_hash = config_hash(job);
  spec.fingerprint = design_fingerprint(job);
  // The vectors: the library controller on the job's own flight.
  SimulationJob flight = job;
  const Eigen::VectorXd lo = spec.u_min, hi = spec.u_max;
  codegen::TestVectors* out = &spec.vectors;
  // The run destroys its controller: the count of samples taken comes back through `out`.
  flight.make_controller = [&]() -> std::unique_ptr<Controller> {
    auto r = std::make_unique<Recorder>(
        job.make_controller(), options.vectors, lo, hi, spec.q, out,
        options.single && !spec.output_feedback() ? job.make_controller() : nullptr);
    return r;
  };
  flight.options.log_trajectory = false;
  run_simulation(flight);
  const Eigen::Index taken = spec.vectors.count;
  if (spec.output_feedback()) {
    spec.vectors.y.conservativeResize(taken, spec.q);
  } else {
    spec.vectors.x.conservativeResize(taken, spec.n);
  }
  spec.vectors.r.conservativeResize(taken, spec.p);
  spec.vectors.u.conservativeResize(taken, spec.m);
  return spec;
}

std::shared_ptr<const codegen::CompiledCode> compile_for(const SimulationJob& job,
                                                         const std::filesystem::path& folder) {
  const codegen::GeneratedFolder f = codegen::read_folder(folder);
  const Eigen::Index q = job.options.measurement.C.rows();
  if (f.q > 0 && f.q != q) {
    throw CodegenError(
        CodegenError::Kind::kBadDirectory,
        "the controller in " + folder.string() + " was generated for " + std::to_string(f.q) +
            " measured outputs, this configuration " +
            (q == 0 ? std::string("feeds back the full state") : "measures " + std::to_string(q)) +
            ": regenerate it with smc codegen from this configuration");
  }
  const std::string print = design_fingerprint(job);
  if (f.fingerprint != print) {
    throw CodegenError(CodegenError::Kind::kBadDirectory,
                       "the controller in " + folder.string() + " was generated from gains " +
                           f.fingerprint + ", this configuration flies gains " + print +
                           ": regenerate it with smc codegen from this configuration");
  }
  return codegen::compile(f);
}

void fly_generated(SimulationJob& job, const std::filesystem::path& folder) {
  std::shared_ptr<const codegen::CompiledCode> code = compile_for(job, folder);
  job.make_controller = [code] { return codegen::make_generated_controller(code); };
}

bool BackToBackRun::same_verdict() const {
  const Verdict& a = generated_verdict;
  const Verdict& b = library_verdict;
  if (a.completed != b.completed || a.settling.settled != b.settling.settled ||
      a.requirements_met != b.requirements_met || a.requirements.size() != b.requirements.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.requirements.size(); ++i) {
    if (a.requirements[i].met != b.requirements[i].met) return false;
  }
  return true;
}

bool BackToBackRun::clamp_changes_verdict() const {
  return clamps && unclamped_verdict.passed() != library_verdict.passed();
}

BackToBackRun back_to_back(const SimulationJob& job, const std::filesystem::path& folder) {
  std::shared_ptr<const codegen::CompiledCode> code = compile_for(job, folder);
  const codegen::GeneratedFolder& f = codegen::folder_of(*code);
  BackToBackRun run;
  auto report = std::make_shared<codegen::BackToBackReport>();
  SimulationJob paired = job;
  paired.make_controller = [&] {
    return codegen::make_back_to_back(codegen::make_generated_controller(code),
                                      job.make_controller(), f.u_min, f.u_max, report,
                                      f.real == codegen::Real::kFloat);
  };
  run.generated = run_simulation(paired);
  run.report = *report;
  run.generated_verdict = judge(job, run.generated);
  const double inf = std::numeric_limits<double>::infinity();
  run.clamps = (f.u_min.array() > -inf).any() || (f.u_max.array() < inf).any();
  SimulationJob clamped = job;
  clamped.make_controller = [&] {
    return std::make_unique<Clamped>(job.make_controller(), f.u_min, f.u_max);
  };
  run.library = run_simulation(clamped);
  run.library_verdict = judge(job, run.library);
  run.unclamped_verdict = run.clamps ? judge(job, run_simulation(job)) : run.library_verdict;
  return run;
}

}  // namespace smc::compose
