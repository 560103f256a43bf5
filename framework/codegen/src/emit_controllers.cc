// The other controllers in C, as sim/controller.cc (fixed gains),
// sim/integral_sliding_controller.cc and sim/integral_action_controller.cc fly them; and the
// dispatch on the controller's kind.

#include <smc/base/error.h>

#include <cmath>

#include "emit_parts.h"

namespace smc::codegen::detail {

std::string emit_sliding_mode(const CodeModel& model, const Sizes& z, const std::string& name,
                              CWriter& w);

namespace {

std::string signature(const std::string& name, CWriter& w) {
  const std::string& R = w.real();
  return "static void " + w.prefix() + "_" + name + "(" + w.prefix() + "_state* st, const " + R +
         "* x, const " + R + "* r, " + R + "* u, " + R + "* s) {\n";
}

// y[i] = Σ_j A[i][j] v[j] for i < rows, or y[i] += that sum when `accumulate`.
std::string mul(const std::string& y, const std::string& A, Eigen::Index rows, Eigen::Index cols,
                const std::string& v, CWriter& w, bool accumulate = false) {
  return "  for (i = 0; i < " + num(rows) + "; ++i) {\n    acc = " + w.lit(0.0) +
         ";\n    for (j = 0; j < " + num(cols) + "; ++j) acc += " + A + "[i * " + num(cols) +
         " + j] * " + v + "[j];\n    " + y + "[i] " + (accumulate ? "+=" : "=") + " acc;\n  }\n";
}

// The same as mul(.., accumulate) into `target` with carries `carry`.
std::string mul_add(const std::string& target, const std::string& carry, const std::string& A,
                    Eigen::Index rows, Eigen::Index cols, const std::string& v, CWriter& w) {
  return "    for (i = 0; i < " + num(rows) + "; ++i) {\n      acc = " + w.lit(0.0) +
         ";\n      for (j = 0; j < " + num(cols) + "; ++j) acc += " + A + "[i * " + num(cols) +
         " + j] * " + v + "[j];\n  " + w.add_to(target + "[i]", carry + "[i]", "acc") + "    }\n";
}

std::string emit_fixed(const CodeModel& model, const Sizes& z, const std::string& name,
                       CWriter& w) {
  const std::string& R = w.real();
  const bool on_error = model.scalar("on_error") != 0.0 && z.p > 0;
  const bool has_x = !all_zero(model.table("x_op")), has_u = !all_zero(model.table("u_op")),
             has_r = !all_zero(model.table("r_op"));
  const std::string L = w.table(name + "_L", model.table("L"), "L");
  const std::string M = w.table(name + "_M", model.table("M"), "M: s = M e");
  const std::string N = w.table(name + "_N", model.table("N"), "N");
  const bool exact_form = !(w.single() && z.p > 0 && z.E.rows() == z.n && z.E.cols() == z.p);
  const std::string F =
      exact_form ? w.table(name + "_F", model.table("F"), "the feedforward F") : "";
  const std::string X =
      on_error && exact_form ? w.table(name + "_X_ss", model.table("X_ss"), "X_ss") : "";
  const std::string xo = has_x ? w.table(name + "_x_op", model.table("x_op"), "x_op") : "";
  const std::string uo = has_u ? w.table(name + "_u_op", model.table("u_op"), "u_op") : "";
  const std::string ro = has_r ? w.table(name + "_r_op", model.table("r_op"), "r_op") : "";
  w.uses_unit_gain = true;
  std::string b = "  " + R + " xt[" + num(z.n) + "], e[" + num(z.n) + "], ne[" + num(z.m) +
                  "], acc, sum = " + w.lit(0.0) + ", gain;\n";
  if (z.p > 0) b += "  " + R + " rt[" + num(z.p) + "];\n";
  b += "  int i, j;\n  (void)r;\n  (void)st;\n";
  b += "  for (i = 0; i < " + num(z.n) + "; ++i) xt[i] = x[i]" + (has_x ? " - " + xo + "[i]" : "") +
       ";\n";
  if (z.p > 0) {
    b += "  for (i = 0; i < " + num(z.p) + "; ++i) rt[i] = r[i]" +
         (has_r ? " - " + ro + "[i]" : "") + ";\n";
  }
  // In single precision the products run on the tracking error d = x~ - E r~ (E: the state
  // each command tracks; d is exact in float where x and r are close) and r~, with the
  // coefficients of r~ formed in double: s = M d + M E' r~, L x~ + F r~ = L d + (F + L E) r~,
  // N e = N d + N E' r~, E' = E - X_ss on the error and E on the state.
  if (!exact_form) {
    const Eigen::MatrixXd Ep = on_error ? Eigen::MatrixXd(z.E - model.table("X_ss")) : z.E;
    const std::string ME = w.table(name + "_ME", model.table("M") * Ep, "M E'");
    const std::string FL =
        w.table(name + "_FLE", model.table("F") + model.table("L") * z.E, "F + L E");
    const std::string NE = w.table(name + "_NE", model.table("N") * Ep, "N E'");
    std::string d;
    for (Eigen::Index i = 0; i < z.n; ++i) {
      for (Eigen::Index j = 0; j < z.p; ++j) {
        if (z.E(i, j) != 0.0) d += "  xt[" + num(i) + "] -= rt[" + num(j) + "];\n";
      }
    }
    b += d + mul("s", M, z.ns, z.n, "xt", w) + mul("s", ME, z.ns, z.p, "rt", w, true) +
         mul("u", L, z.m, z.n, "xt", w) + mul("u", FL, z.m, z.p, "rt", w, true) +
         mul("ne", N, z.m, z.n, "xt", w) + mul("ne", NE, z.m, z.p, "rt", w, true) + "  (void)e;\n";
  } else {
    if (on_error) {
      b += mul("e", X, z.n, z.p, "rt", w) + "  for (i = 0; i < " + num(z.n) +
           "; ++i) e[i] = xt[i] - e[i];\n";
    } else {
      b += "  for (i = 0; i < " + num(z.n) + "; ++i) e[i] = xt[i];\n";
    }
    b += mul("s", M, z.ns, z.n, "e", w) + mul("u", L, z.m, z.n, "xt", w);
    if (z.p > 0) b += mul("u", F, z.m, z.p, "rt", w, true);
    b += mul("ne", N, z.m, z.n, "e", w);
  }
  b += "  for (i = 0; i < " + num(z.ns) +
       "; ++i) sum += s[i] * s[i];\n  gain = " + w.lit(model.scalar("rho")) + " * " + w.prefix() +
       "_unit_gain(" + w.libm("sqrt") + "(sum));\n  for (i = 0; i < " + num(z.m) +
       "; ++i) u[i] += gain * ne[i];\n";
  if (has_u) b += "  for (i = 0; i < " + num(z.m) + "; ++i) u[i] += " + uo + "[i];\n";
  w.functions += "/* Fixed gains: u = u_op + L x~ + F r~ + rho g(|M e|) N e. */\n" +
                 signature(name, w) + b + "}\n\n";
  return w.prefix() + "_" + name;
}

std::string emit_integral_sliding(const CodeModel& model, const Sizes& z, const std::string& name,
                                  CWriter& w) {
  const std::string& R = w.real();
  const LawCode law = emit_law(model.parts.at(0), z.ns, name + "_law", w);
  const bool has_x = !all_zero(model.table("x_op")), has_u = !all_zero(model.table("u_op")),
             has_r = !all_zero(model.table("r_op"));
  const std::string L = w.table(name + "_L", model.table("L"), "the linear part L");
  const std::string F = w.table(name + "_F", model.table("F"), "the feedforward F");
  const std::string G = w.table(name + "_G", model.table("G"), "the surface G");
  const std::string W = w.table(name + "_W", model.table("W"), "W = (G B)^-1");
  const std::string A = w.table(name + "_A", model.table("A"), "the nominal A");
  const std::string B = w.table(name + "_B", model.table("B"), "the nominal B");
  const std::string xo = has_x ? w.table(name + "_x_op", model.table("x_op"), "x_op") : "";
  const std::string uo = has_u ? w.table(name + "_u_op", model.table("u_op"), "u_op") : "";
  const std::string ro = has_r ? w.table(name + "_r_op", model.table("r_op"), "r_op") : "";
  const std::string f = name + "_";
  w.fields += "  int " + f + "started; /* x~(0) taken */\n  " + R + " " + f + "x0[" + num(z.n) +
              "], " + f + "x_prev[" + num(z.n) + "], " + f + "z[" + num(z.n) + "], " + f +
              "u0_prev[" + num(z.m) + "]; /* the integral sliding surface's memory */\n";
  if (w.single()) w.fields += "  " + R + " " + f + "z_c[" + num(z.n) + "]; /* z's carries */\n";
  w.init += "  st->" + f + "started = 0;\n  for (i = 0; i < " + num(z.n) + "; ++i) st->" + f +
            "x0[i] = st->" + f + "x_prev[i] = st->" + f + "z[i] = " + w.lit(0.0) +
            ";\n  for (i = 0; i < " + num(z.m) + "; ++i) st->" + f + "u0_prev[i] = " + w.lit(0.0) +
            ";\n";
  if (w.single()) {
    w.init +=
        "  for (i = 0; i < " + num(z.n) + "; ++i) st->" + f + "z_c[i] = " + w.lit(0.0) + ";\n";
  }
  std::string b = "  " + R + " xt[" + num(z.n) + "], e[" + num(z.n) + "], u0[" + num(z.m) +
                  "], hu[" + num(z.m) + "], psi[" + num(z.ns) + "], acc;\n";
  if (z.p > 0) b += "  " + R + " rt[" + num(z.p) + "];\n";
  b += "  int i, j;\n  (void)r;\n";
  b += "  for (i = 0; i < " + num(z.n) + "; ++i) xt[i] = x[i]" + (has_x ? " - " + xo + "[i]" : "") +
       ";\n" + mul("u0", L, z.m, z.n, "xt", w);
  if (z.p > 0) {
    b += "  for (i = 0; i < " + num(z.p) + "; ++i) rt[i] = r[i]" +
         (has_r ? " - " + ro + "[i]" : "") + ";\n" + mul("u0", F, z.m, z.p, "rt", w, true);
  }
  const std::string h = w.lit(z.period), half_h = w.lit(0.5 * z.period);
  b += "  if (!st->" + f + "started) {\n    for (i = 0; i < " + num(z.n) + "; ++i) {\n      st->" +
       f + "x0[i] = xt[i];\n      st->" + f + "z[i] = " + w.lit(0.0) + ";\n" +
       (w.single() ? "      st->" + f + "z_c[i] = " + w.lit(0.0) + ";\n" : std::string()) +
       "    }\n    st->" + f +
       "started = 1;\n  } else {\n    /* z += the integral over the sample just ended: A x~ by the "
       "trapezoid, B u_0 exactly. */\n    for (i = 0; i < " +
       num(z.n) + "; ++i) e[i] = (st->" + f + "x_prev[i] + xt[i]) * " + half_h + ";\n" +
       mul_add("st->" + f + "z", "st->" + f + "z_c", A, z.n, z.n, "e", w) + "    for (i = 0; i < " +
       num(z.m) + "; ++i) hu[i] = st->" + f + "u0_prev[i] * " + h + ";\n" +
       mul_add("st->" + f + "z", "st->" + f + "z_c", B, z.n, z.m, "hu", w) + "  }\n";
  b += "  for (i = 0; i < " + num(z.n) + "; ++i) e[i] = xt[i] - st->" + f + "x0[i] - st->" + f +
       "z[i];\n" + mul("s", G, z.ns, z.n, "e", w);
  b += law.psi + mul("hu", W, z.m, z.ns, "psi", w) + "  for (j = 0; j < " + num(z.m) +
       "; ++j) u[j] = u0[j] + hu[j];\n";
  if (has_u) b += "  for (i = 0; i < " + num(z.m) + "; ++i) u[i] += " + uo + "[i];\n";
  b += law.advance + "  for (i = 0; i < " + num(z.n) + "; ++i) st->" + f +
       "x_prev[i] = xt[i];\n  for (i = 0; i < " + num(z.m) + "; ++i) st->" + f +
       "u0_prev[i] = u0[i];\n";
  w.functions +=
      "/* Integral sliding mode: u = u_op + u_0 + W psi(sigma), no reaching phase. */\n" +
      signature(name, w) + b + "}\n\n";
  return w.prefix() + "_" + name;
}

std::string emit_integral_action(const CodeModel& model, const Sizes& z, const std::string& name,
                                 CWriter& w) {
  const std::string& R = w.real();
  const Eigen::MatrixXd& Hm = model.table("H");
  const Eigen::Index p = Hm.rows();
  // Output feedback: the tracked outputs the sensors measure are integrated from the reading,
  // K_read y, as IntegralActionController does.
  const Eigen::VectorXd read = model.table("read");
  const bool reads = !all_zero(read);
  if (reads && (z.reading.empty() || read.size() != p || model.table("K_read").rows() != p ||
                model.table("K_read").cols() != z.q)) {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "integral action on the sensors' reading of a tracked output needs the "
                       "estimator of the same loop: generate with its [measurement] and "
                       "[estimator]");
  }
  Sizes inner = z;
  inner.n = z.n + p;
  const std::string inner_name = emit_controller(model.parts.at(0), inner, name + "i", w);
  const bool reads_all = reads && (read.array() != 0.0).all();
  const std::string H = reads_all ? "" : w.table(name + "_H", Hm, "the tracked outputs y = H x");
  const Eigen::MatrixXd& Lr = model.table("L_r");
  const std::string L_r =
      Lr.size() > 0 ? w.table(name + "_L_r", Lr, "du/dx_r, for the anti-windup") : "";
  const Eigen::VectorXd lo = model.table("u_min"), hi = model.table("u_max");
  const std::string xr = name + "_xr";
  w.fields += "  " + R + " " + xr + "[" + num(p) + "]; /* the integrals of the tracking error */\n";
  w.init += "  for (i = 0; i < " + num(p) + "; ++i) st->" + xr + "[i] = " + w.lit(0.0) + ";\n";
  if (w.single()) {
    w.fields += "  " + R + " " + xr + "_c[" + num(p) + "]; /* their compensated sums' carries */\n";
    w.init += "  for (i = 0; i < " + num(p) + "; ++i) st->" + xr + "_c[i] = " + w.lit(0.0) + ";\n";
  }
  std::string b =
      "  " + R + " xa[" + num(p + z.n) + "], step[" + num(p) + "], acc;\n  int i, j, hold = 0;\n";
  b += "  for (i = 0; i < " + num(p) + "; ++i) xa[i] = st->" + xr + "[i];\n  for (i = 0; i < " +
       num(z.n) + "; ++i) xa[" + num(p) + " + i] = x[i];\n  " + inner_name + "(st, xa, r, u, s);\n";
  if (reads) {
    const std::string K = w.table(name + "_K_read", model.table("K_read"),
                                  "the measured tracked outputs from the reading: K_read y");
    for (Eigen::Index i = 0; i < p; ++i) {
      const bool from_y = read(i) != 0.0;
      const std::string row = num(i * (from_y ? z.q : z.n));
      b += "  acc = " + w.lit(0.0) + ";\n  for (j = 0; j < " + num(from_y ? z.q : z.n) +
           "; ++j) acc += " + (from_y ? K : H) + "[" + row + " + j] * " +
           (from_y ? z.reading : std::string("x")) + "[j];\n  step[" + num(i) + "] = acc;\n";
    }
  } else {
    b += mul("step", H, p, z.n, "x", w);
  }
  b +=
      "  for (i = 0; i < " + num(p) + "; ++i) step[i] = " + w.macro() + "_TS * (r[i] - step[i]);\n";
  // Conditional integration: hold x_r when a step would push a command beyond its limit
  // further out (any saturation when the direction is unknown).
  for (Eigen::Index j = 0; j < z.m; ++j) {
    const bool upper = std::isfinite(hi(j)), lower = std::isfinite(lo(j));
    if (!upper && !lower) continue;
    const std::string above = upper ? "u[" + num(j) + "] > " + w.lit(hi(j)) : "0";
    const std::string below = lower ? "u[" + num(j) + "] < " + w.lit(lo(j)) : "0";
    if (L_r.empty()) {
      b += "  if (" + above + " || " + below + ") hold = 1;\n";
      continue;
    }
    b += "  if (" + above + " || " + below + ") {\n    acc = " + w.lit(0.0) +
         ";\n    for (j = 0; j < " + num(p) + "; ++j) acc += " + L_r + "[" + num(j * p) +
         " + j] * step[j];\n    if (((" + above + ") && acc > " + w.lit(0.0) + ") || ((" + below +
         ") && acc < " + w.lit(0.0) + ")) hold = 1;\n  }\n";
  }
  b += "  (void)j;\n  if (!hold) {\n    for (i = 0; i < " + num(p) + "; ++i) {\n" +
       w.add_to("st->" + xr + "[i]", "st->" + xr + "_c[i]", "step[i]") + "    }\n  }\n";
  w.functions +=
      "/* Integral action: the inner controller on [x_r; x], x_r += Ts (r - H x) unless "
      "that winds up" +
      std::string(reads ? "; H x of a measured output read from the sensors (K_read y)" : "") +
      ". */\n" + signature(name, w) + b + "}\n\n";
  return w.prefix() + "_" + name;
}

}  // namespace

std::string product(const std::string& y, const std::string& A, Eigen::Index rows,
                    Eigen::Index cols, const std::string& v, int depth) {
  const std::string in = indent(depth);
  return in + "for (i = 0; i < " + num(rows) + "; ++i) {\n" + in + "  " + y + "[i] = 0;\n" + in +
         "  for (j = 0; j < " + num(cols) + "; ++j) " + y + "[i] += " + A + "[i * " + num(cols) +
         " + j] * " + v + "[j];\n" + in + "}\n";
}

std::string emit_controller(const CodeModel& model, const Sizes& z, const std::string& name,
                            CWriter& w) {
  if (!model.refusal.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated, "controller: " + model.refusal);
  }
  if (model.kind == "sliding_mode") return emit_sliding_mode(model, z, name, w);
  if (model.kind == "fixed_gains") return emit_fixed(model, z, name, w);
  if (model.kind == "integral_sliding") return emit_integral_sliding(model, z, name, w);
  if (model.kind == "integral_action") return emit_integral_action(model, z, name, w);
  throw CodegenError(CodegenError::Kind::kNotGenerated,
                     "controller '" + model.kind + "' has no code generator");
}

}  // namespace smc::codegen::detail
