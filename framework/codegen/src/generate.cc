// The generated file pair: header, tables, parts, init and step; the README and the manifest.

#include <smc/base/error.h>
#include <smc/codegen/generate.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "c_writer.h"
#include "emit_parts.h"
#include "generated_text.h"
#include "test_vectors.h"

namespace smc::codegen {

using detail::CWriter;
using detail::num;

const char* to_string(Real real) {
  return real == Real::kFloat ? "float" : "double";
}

const char* version() {
  return SMC_VERSION;
}

std::string refusal(const CodeModel& model) {
  return model.first_refusal();
}

std::string prefix_refusal(const std::string& prefix) {
  static const std::array<const char*, 37> keywords = {
      "auto",     "break",  "case",   "char",     "const",     "continue", "default",  "do",
      "double",   "else",   "enum",   "extern",   "float",     "for",      "goto",     "if",
      "inline",   "int",    "long",   "register", "restrict",  "return",   "short",    "signed",
      "sizeof",   "static", "struct", "switch",   "typedef",   "union",    "unsigned", "void",
      "volatile", "while",  "_Bool",  "_Complex", "_Imaginary"};
  if (prefix.empty()) return "the prefix is empty: give a C identifier such as aircraft_smc";
  if (prefix.size() > 31) {
    return "the prefix '" + prefix + "' has " + std::to_string(prefix.size()) +
           " characters: give at most 31 (C99's external identifiers)";
  }
  if (std::isdigit(static_cast<unsigned char>(prefix[0])) || prefix[0] == '_') {
    return "the prefix '" + prefix + "' starts with '" + prefix.substr(0, 1) +
           "': start it with a letter";
  }
  for (const char c : prefix) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
      return "the prefix '" + prefix + "' has '" + std::string(1, c) +
             "': use only letters, digits and '_'";
    }
  }
  for (const char* k : keywords) {
    if (prefix == k) return "the prefix '" + prefix + "' is a C keyword: choose another name";
  }
  return {};
}

namespace {

void check(const ControllerSpec& spec) {
  const auto bad = [](const std::string& why) {
    throw CodegenError(CodegenError::Kind::kBadOptions, "codegen: " + why);
  };
  if (spec.n <= 0 || spec.m <= 0 || spec.ns <= 0 || spec.p < 0) bad("the controller has no sizes");
  if (!(spec.period > 0.0) || !std::isfinite(spec.period)) {
    bad("the control period must be > 0 and finite");
  }
  if (spec.u_min.size() != spec.m || spec.u_max.size() != spec.m ||
      spec.u_initial.size() != spec.m) {
    bad("the input limits and the initial command need one entry per input");
  }
  if (!spec.u_initial.allFinite()) bad("the initial command is not finite");
  if (spec.q < 0) bad("the number of measured outputs is negative");
  if (spec.output_feedback() != !spec.estimator.kind.empty()) {
    bad("an estimator needs measured outputs (q > 0), and measured outputs an estimator");
  }
  if (static_cast<Eigen::Index>(spec.output_names.size()) != spec.q) {
    bad("the measured outputs need one name each");
  }
  const Eigen::MatrixXd& in = spec.output_feedback() ? spec.vectors.y : spec.vectors.x;
  const Eigen::Index in_cols = spec.output_feedback() ? spec.q : spec.n;
  if (in.cols() != in_cols || spec.vectors.u.cols() != spec.m || spec.vectors.r.cols() != spec.p ||
      in.rows() != spec.vectors.u.rows() || in.rows() != spec.vectors.r.rows()) {
    bad("the test vectors do not have the controller's sizes");
  }
}

std::string source(const ControllerSpec& spec, const Target& t, CWriter& w, const std::string& top,
                   const detail::ObserverCode* observer) {
  const std::string P = t.prefix, U = detail::upper(t.prefix), in = detail::step_input(spec);
  const std::string& R = w.real();
  const std::string u_initial =
      w.table("u_initial", spec.u_initial, "the command held before the first sample");
  std::string step = "int " + P + "_step(" + P + "_state* st, const " + R + " " + in +
                     "[], const " + R + " r[], " + R + " u[]) {\n  " + P + "_state next;\n";
  if (observer != nullptr) step += "  " + R + " x[" + num(spec.n) + "]; /* the estimate */\n";
  step += "  int i;\n";
  if (observer != nullptr && observer->fresh != "1") {
    step += "  if (" + observer->fresh +
            ") { /* a sensor sample: y is read */\n    for (i = 0; i < " + num(spec.q) +
            "; ++i) {\n      if (!isfinite(y[i])) return " + P + "_hold(st, u, " + U +
            "_FAULT_INPUT);\n    }\n  }\n";
  } else {
    const Eigen::Index count = observer != nullptr ? spec.q : spec.n;
    step += "  for (i = 0; i < " + num(count) + "; ++i) {\n    if (!isfinite(" + in +
            "[i])) return " + P + "_hold(st, u, " + U + "_FAULT_INPUT);\n  }\n";
  }
  if (spec.p > 0) {
    step += "  for (i = 0; i < " + num(spec.p) + "; ++i) {\n    if (!isfinite(r[i])) return " + P +
            "_hold(st, u, " + U + "_FAULT_INPUT);\n  }\n";
  }
  step += "  next = *st;\n";
  if (observer != nullptr) step += "  " + observer->function + "(&next, y, st->u, x);\n";
  step += "  " + top + "(&next, x, r, u, next.s);\n  for (i = 0; i < " + num(spec.m) +
          "; ++i) {\n    if (!isfinite(u[i])) return " + P + "_hold(st, u, " + U +
          "_FAULT_OUTPUT);\n  }\n";
  for (Eigen::Index j = 0; j < spec.m; ++j) {
    const std::string uj = "u[" + num(j) + "]";
    if (std::isfinite(spec.u_max(j))) {
      step += "  if (" + uj + " > " + w.lit(spec.u_max(j)) + ") " + uj + " = " +
              w.lit(spec.u_max(j)) + ";\n";
    }
    if (std::isfinite(spec.u_min(j))) {
      step += "  if (" + uj + " < " + w.lit(spec.u_min(j)) + ") " + uj + " = " +
              w.lit(spec.u_min(j)) + ";\n";
    }
  }
  step += "  for (i = 0; i < " + num(spec.m) + "; ++i) next.u[i] = u[i];\n  next.fault = " + U +
          "_OK;\n  *st = next;\n  return " + U + "_OK;\n}\n";
  const std::string hold =
      "/* A fault: the last command again, the memory unchanged. */\nstatic int " + P + "_hold(" +
      P + "_state* st, " + R + " u[], int code) {\n  int i;\n  for (i = 0; i < " + num(spec.m) +
      "; ++i) u[i] = st->u[i];\n  st->fault = code;\n  ++st->faults;\n  return code;\n}\n\n";
  const std::string init = "void " + P + "_init(" + P +
                           "_state* st) {\n  int i;\n  for (i = 0; i < " + num(spec.m) +
                           "; ++i) st->u[i] = " + u_initial + "[i];\n  for (i = 0; i < " +
                           num(spec.ns) + "; ++i) st->s[i] = " + w.lit(0.0) + ";\n" + w.init +
                           "  st->faults = 0;\n  st->fault = " + U + "_OK;\n}\n\n";
  return detail::banner(spec, t) + "\n#include \"" + P + ".h\"\n\n#include <math.h>\n\n" +
         w.tables_text + "\n" + w.functions + hold + init + step;
}

// The smoothing among the parts: the one model with a "width".
const CodeModel* find_smoothing(const CodeModel& model) {
  for (const CodeModel& part : model.parts) {
    if (part.has("width")) return &part;
    if (const CodeModel* found = find_smoothing(part)) return found;
  }
  return nullptr;
}

}  // namespace

std::vector<GeneratedFile> generate(const ControllerSpec& spec, const Target& target) {
  if (const std::string why = prefix_refusal(target.prefix); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kBadOptions, "codegen: " + why);
  }
  check(spec);
  if (const std::string why = refusal(spec.model); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "codegen: this controller cannot be generated: " + why);
  }
  if (const std::string why = refusal(spec.estimator); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "codegen: this estimator cannot be generated: " + why);
  }
  CWriter w(target);
  detail::Sizes sizes{spec.n, spec.m, spec.p, spec.ns, spec.period, spec.tracked, {}, 0};
  detail::ObserverCode observer;
  long long sensor_every = 1;
  if (spec.output_feedback()) {
    observer =
        detail::emit_observer(spec.estimator, spec.n, spec.m, spec.q, spec.estimate_start, "o", w);
    sensor_every = static_cast<long long>(spec.estimator.scalar("sensor_every"));
    sizes.reading = observer.reading;
    sizes.q = spec.q;
  }
  const std::string top = detail::emit_controller(spec.model, sizes, "c", w);
  const CodeModel* smoothing = find_smoothing(spec.model);
  if (smoothing != nullptr) w.functions = detail::emit_smoothing(*smoothing, w) + w.functions;
  std::vector<GeneratedFile> files;
  files.push_back({target.prefix + ".h", detail::header_text(spec, target, w, sensor_every)});
  files.push_back({target.prefix + ".c",
                   source(spec, target, w, top, spec.output_feedback() ? &observer : nullptr)});
  files.push_back({target.prefix + "_test_vectors.h", detail::test_vectors(spec, target, w)});
  files.push_back({"README.md", detail::readme_text(spec, target, w)});
  files.push_back({"codegen.json", detail::manifest_text(spec, target)});
  return files;
}

}  // namespace smc::codegen
