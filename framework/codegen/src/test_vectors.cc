// The test vectors as C tables.

#include "test_vectors.h"

#include <cctype>

namespace smc::codegen::detail {

double vector_tolerance(Real real) {
  return real == Real::kFloat ? 1e-5 : 1e-13;
}

namespace {

std::string rows(const Eigen::MatrixXd& v, const CWriter& w) {
  std::string text;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    text += "  {";
    for (Eigen::Index j = 0; j < v.cols(); ++j) text += (j ? ", " : "") + w.lit(v(i, j));
    text += "},\n";
  }
  return text;
}

}  // namespace

std::string test_vectors(const ControllerSpec& spec, const Target& t, const CWriter& w) {
  const std::string U = w.macro();
  const std::string P = t.prefix, R = w.real();
  const bool of = spec.output_feedback();
  const std::string in = of ? "y" : "x";
  const Eigen::MatrixXd& inputs = of ? spec.vectors.y : spec.vectors.x;
  const Eigen::Index count = inputs.rows();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(spec.m);
  if (count > 0) scale = spec.vectors.u.cwiseAbs().colwise().maxCoeff().transpose();
  for (Eigen::Index j = 0; j < spec.m; ++j) {
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  }
  char tol[32];
  std::snprintf(tol, sizeof tol, "%g", vector_tolerance(t.real));
  std::string h = "/*\n * " + P + "_test_vectors.h: " + std::to_string(count) +
                  " consecutive samples of the library " +
                  (of ? "estimator and controller" : "controller") + " of\n * " + spec.config_name +
                  " from its reset (gains fingerprint " + spec.fingerprint + "). Call " + P +
                  "_init(), then\n * " + P + "_step() on each row of " + in +
                  " and r in order: each command u must equal\n * " + P + "_test_u to " + U +
                  "_TEST_TOLERANCE times its input's " + P + "_test_u_scale.\n */\n";
  h += "#ifndef " + U + "_TEST_VECTORS_H\n#define " + U + "_TEST_VECTORS_H\n\n#include \"" + P +
       ".h\"\n\n";
  h += "#define " + U + "_TEST_COUNT " + std::to_string(count) + "\n#define " + U +
       "_TEST_TOLERANCE " + tol + "\n\n";
  if (count == 0) return h + "#endif\n";
  h += "static const " + R + " " + P + "_test_" + in + "[" + std::to_string(count) + "][" +
       std::to_string(inputs.cols()) + "] = {\n" + rows(inputs, w) + "};\n\n";
  if (spec.p > 0) {
    h += "static const " + R + " " + P + "_test_r[" + std::to_string(count) + "][" +
         std::to_string(spec.p) + "] = {\n" + rows(spec.vectors.r, w) + "};\n\n";
  }
  h += "static const " + R + " " + P + "_test_u[" + std::to_string(count) + "][" +
       std::to_string(spec.m) + "] = {\n" + rows(spec.vectors.u, w) + "};\n\n";
  std::string list;
  for (Eigen::Index j = 0; j < spec.m; ++j) list += (j ? ", " : "") + w.lit(scale(j));
  h += "static const " + R + " " + P + "_test_u_scale[" + std::to_string(spec.m) + "] = {" + list +
       "};\n\n#endif\n";
  return h;
}

}  // namespace smc::codegen::detail
