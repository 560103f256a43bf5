// The smoothings in C: the unit gain g(‖v‖) and the smoothed sign, as smoothings/*.cc compute
// them.

#include <smc/base/error.h>

#include "emit_parts.h"

namespace smc::codegen::detail {

namespace {

struct Bodies {
  std::string sign, unit_gain;
};

Bodies bodies(const std::string& kind, double width, CWriter& w) {
  const std::string zero = w.lit(0.0), one = w.lit(1.0), d = w.lit(width);
  if (kind == "none") {
    return {"  return v > " + zero + " ? " + one + " : (v < " + zero + " ? -" + one + " : " + zero +
                ");\n",
            "  return norm > " + zero + " ? " + one + " / norm : " + zero + ";\n"};
  }
  if (kind == "unit_vector_delta") {
    return {"  const " + w.real() + " d = " + w.libm("fabs") + "(v) + " + d + ";\n  return d > " +
                zero + " ? v / d : " + zero + ";\n",
            "  return norm > " + zero + " ? " + one + " / (norm + " + d + ") : " + zero + ";\n"};
  }
  if (kind == "saturation") {
    return {"  const " + w.real() + " q = v / " + d + ";\n  return q < -" + one + " ? -" + one +
                " : (" + one + " < q ? " + one + " : q);\n",
            "  if (!(norm > " + zero + ")) return " + zero + ";\n  return " + one + " / (norm < " +
                d + " ? " + d + " : norm);\n"};
  }
  if (kind == "tanh") {
    const std::string tanh = w.libm("tanh");
    return {"  return " + tanh + "(v / " + d + ");\n",
            "  " + w.real() + " q;\n  if (!(norm > " + zero + ")) return " + zero +
                ";\n  q = norm / " + d + ";\n  if (q < " + w.lit(1e-4) + ") return (" + one +
                " - q * q / " + w.lit(3.0) + ") / " + d + ";\n  return " + tanh + "(q) / norm;\n"};
  }
  throw CodegenError(CodegenError::Kind::kNotGenerated,
                     "smoothing '" + kind + "' has no code generator");
}

}  // namespace

std::string emit_smoothing(const CodeModel& smoothing, CWriter& w) {
  if (!smoothing.refusal.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated, smoothing.refusal);
  }
  if (!w.uses_sign && !w.uses_unit_gain) return {};
  const Bodies b = bodies(smoothing.kind, smoothing.scalar("width"), w);
  std::string text =
      "/* Smoothing '" + smoothing.kind + "', width " + w.lit(smoothing.scalar("width")) + ". */\n";
  if (w.uses_sign) {
    text += "static " + w.real() + " " + w.prefix() + "_sign(" + w.real() + " v) {\n" + b.sign +
            "}\n\n";
  }
  if (w.uses_unit_gain) {
    text += "static " + w.real() + " " + w.prefix() + "_unit_gain(" + w.real() + " norm) {\n" +
            b.unit_gain + "}\n\n";
  }
  return text;
}

}  // namespace smc::codegen::detail
