// The reaching laws' ψ(s) and their state in C, as laws/*.cc compute them.

#include <smc/base/error.h>

#include "emit_parts.h"

namespace smc::codegen::detail {

namespace {

std::string sign(CWriter& w, const std::string& v) {
  w.uses_sign = true;
  return w.prefix() + "_sign(" + v + ")";
}

// A per-channel loop over i < m around `body`.
std::string per_channel(Eigen::Index m, const std::string& body) {
  return "  for (i = 0; i < " + std::to_string(m) + "; ++i) {\n" + body + "  }\n";
}

}  // namespace

LawCode emit_law(const CodeModel& law, Eigen::Index m, const std::string& id, CWriter& w) {
  if (!law.refusal.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated, "reaching law: " + law.refusal);
  }
  const std::string& R = w.real();
  LawCode code;
  if (law.kind == "switching_rate") {
    const std::string k = w.table(id + "_k", law.table("k"), "the switching rate k");
    code.psi = per_channel(m, "    psi[i] = -" + k + "[i] * " + sign(w, "s[i]") + ";\n");
    return code;
  }
  if (law.kind == "power_rate") {
    const std::string k = w.table(id + "_k", law.table("k"), "the gain k");
    code.psi = per_channel(m, "    psi[i] = -" + k + "[i] * " + w.libm("pow") + "(" +
                                  w.libm("fabs") + "(s[i]), " + w.lit(law.scalar("alpha")) +
                                  ") * " + sign(w, "s[i]") + ";\n");
    return code;
  }
  if (law.kind == "double_power") {
    const std::string k1 = w.table(id + "_k1", law.table("k1"), "the gain k1 of |s|^alpha1");
    const std::string k2 = w.table(id + "_k2", law.table("k2"), "the gain k2 of |s|^alpha2");
    const std::string pow = w.libm("pow");
    code.psi = per_channel(
        m, "    const " + R + " a = " + w.libm("fabs") + "(s[i]);\n    psi[i] = -(" + k1 +
               "[i] * " + pow + "(a, " + w.lit(law.scalar("alpha1")) + ") + " + k2 + "[i] * " +
               pow + "(a, " + w.lit(law.scalar("alpha2")) + ")) * " + sign(w, "s[i]") + ";\n");
    return code;
  }
  if (law.kind == "super_twisting") {
    const std::string k1 = w.table(id + "_k1", law.table("k1"), "the gain k1 of |s|^1/2");
    const std::string k2 = w.table(id + "_k2", law.table("k2"), "the gain k2 of the integral");
    const std::string state = id + "_w";
    w.fields +=
        "  " + R + " " + state + "[" + std::to_string(m) + "]; /* super-twisting's integral w */\n";
    w.init += "  for (i = 0; i < " + std::to_string(m) + "; ++i) st->" + state +
              "[i] = " + w.lit(0.0) + ";\n";
    code.psi =
        per_channel(m, "    psi[i] = -" + k1 + "[i] * " + w.libm("sqrt") + "(" + w.libm("fabs") +
                           "(s[i])) * " + sign(w, "s[i]") + " + st->" + state + "[i];\n");
    if (w.single()) {
      w.fields += "  " + R + " " + state + "_c[" + std::to_string(m) + "]; /* w's carries */\n";
      w.init += "  for (i = 0; i < " + std::to_string(m) + "; ++i) st->" + state +
                "_c[i] = " + w.lit(0.0) + ";\n";
      code.advance = per_channel(
          m, w.add_to("st->" + state + "[i]", "st->" + state + "_c[i]",
                      "-(" + w.macro() + "_TS * " + k2 + "[i] * " + sign(w, "s[i]") + ")"));
    } else {
      code.advance = per_channel(m, "    st->" + state + "[i] -= " + w.macro() + "_TS * " + k2 +
                                        "[i] * " + sign(w, "s[i]") + ";\n");
    }
    return code;
  }
  if (law.kind == "adaptive_gain") {
    const std::string k0 = w.table(id + "_k0", law.table("k0"), "the initial gain K(0)");
    const std::string gamma = w.table(id + "_gamma", law.table("gamma"), "the adaptation rate");
    const std::string eps = w.table(id + "_epsilon", law.table("epsilon"), "the band on |s|");
    const std::string lo = w.table(id + "_k_min", law.table("k_min"), "the floor of K");
    const std::string hi = w.table(id + "_k_max", law.table("k_max"), "the ceiling of K");
    const std::string state = id + "_K";
    w.fields += "  " + R + " " + state + "[" + std::to_string(m) + "]; /* the adapted gain K */\n";
    w.init +=
        "  for (i = 0; i < " + std::to_string(m) + "; ++i) st->" + state + "[i] = " + k0 + "[i];\n";
    code.psi = per_channel(m, "    psi[i] = -st->" + state + "[i] * " + sign(w, "s[i]") + ";\n");
    const std::string one = w.lit(1.0), zero = w.lit(0.0);
    if (w.single()) {
      // K's increments summed with a carry (reset where K meets its floor or ceiling).
      const std::string c = "st->" + state + "_c[i]";
      w.fields += "  " + R + " " + state + "_c[" + std::to_string(m) + "]; /* K's carries */\n";
      w.init += "  for (i = 0; i < " + std::to_string(m) + "; ++i) st->" + state +
                "_c[i] = " + zero + ";\n";
      code.advance = per_channel(
          m, "    const " + R + " a = " + w.libm("fabs") + "(s[i]);\n    const " + R +
                 " direction = a > " + eps + "[i] ? " + one + " : (a < " + eps + "[i] ? -" + one +
                 " : " + zero + ");\n    const " + R + " y_ = " + w.macro() + "_TS * " + gamma +
                 "[i] * a * direction - " + c + ";\n    " + R + " k = st->" + state +
                 "[i] + y_;\n    " + c + " = (k - st->" + state + "[i]) - y_;\n    if (k < " + lo +
                 "[i]) {\n      k = " + lo + "[i];\n      " + c + " = " + zero +
                 ";\n    }\n    if (" + hi + "[i] < k) {\n      k = " + hi + "[i];\n      " + c +
                 " = " + zero + ";\n    }\n    st->" + state + "[i] = k;\n");
      return code;
    }
    code.advance = per_channel(
        m, "    const " + R + " a = " + w.libm("fabs") + "(s[i]);\n    const " + R +
               " direction = a > " + eps + "[i] ? " + one + " : (a < " + eps + "[i] ? -" + one +
               " : " + zero + ");\n    " + R + " k = st->" + state + "[i] + " + w.macro() +
               "_TS * " + gamma + "[i] * a * direction;\n    if (k < " + lo + "[i]) k = " + lo +
               "[i];\n    if (" + hi + "[i] < k) k = " + hi + "[i];\n    st->" + state +
               "[i] = k;\n");
    return code;
  }
  if (law.kind == "unit_vector") {
    const std::string P1 =
        w.table(id + "_P1", law.table("P1"), "P1, with P1 Lambda3* + Lambda3*' P1 + I = 0");
    w.uses_unit_gain = true;
    code.psi = "  {\n    " + R + " v[" + std::to_string(m) + "], sum = " + w.lit(0.0) +
               ", gain;\n" + product("v", P1, m, m, "s", 2) + "    for (i = 0; i < " +
               std::to_string(m) + "; ++i) sum += v[i] * v[i];\n    gain = -" +
               w.lit(law.scalar("rho")) + " * " + w.prefix() + "_unit_gain(" + w.libm("sqrt") +
               "(sum));\n    for (i = 0; i < " + std::to_string(m) +
               "; ++i) psi[i] = gain * v[i];\n  }\n";
    return code;
  }
  throw CodegenError(CodegenError::Kind::kNotGenerated,
                     "reaching law '" + law.kind + "' has no code generator");
}

}  // namespace smc::codegen::detail
