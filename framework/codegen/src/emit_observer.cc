// The linear observer (luenberger, kalman) in C, as estimation/src/linear_observer.cc flies it:
// x~- = Phi x~ + Gamma (u - u_op), and at sensor samples x~ = x~- + M (y - y_op - C x~-).

#include <smc/base/error.h>

#include <cmath>

#include "emit_parts.h"

namespace smc::codegen::detail {

namespace {

// y[i] = Σ_j A[i][j] v[j] summed from zero in order, `op` "=" or "+=" (then y[i] += the sum).
std::string rows_times(const std::string& y, const std::string& A, Eigen::Index rows,
                       Eigen::Index cols, const std::string& v, const std::string& op, int depth,
                       const CWriter& w) {
  const std::string in = indent(depth);
  return in + "for (i = 0; i < " + num(rows) + "; ++i) {\n" + in + "  acc = " + w.lit(0.0) + ";\n" +
         in + "  for (j = 0; j < " + num(cols) + "; ++j) acc += " + A + "[i * " + num(cols) +
         " + j] * " + v + "[j];\n" + in + "  " + y + "[i] " + op + " acc;\n" + in + "}\n";
}

void expect(const CodeModel& model, const char* name, Eigen::Index rows, Eigen::Index cols) {
  const Eigen::MatrixXd& t = model.table(name);
  if (t.rows() != rows || t.cols() != cols || !t.allFinite()) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       std::string("codegen: the estimator's ") + name + " is " +
                           std::to_string(t.rows()) + "x" + std::to_string(t.cols()) +
                           (t.allFinite() ? "" : " (not finite)") + ", not " +
                           std::to_string(rows) + "x" + std::to_string(cols));
  }
}

// The C names of the estimator's tables and state ("" for an offset that is zero).
struct Tables {
  std::string Phi, Gamma, C, M, xo, uo, yo;
  std::string f;    // "st->ID_": the state's members.
  std::string add;  // Single precision: the compensated add.
};

// The library's order (double): pred = Phi x~; pred += Gamma du; x~ = pred.
std::string predict_exact(const Tables& t, Eigen::Index n, Eigen::Index m, const CWriter& w) {
  const std::string du = t.uo.empty() ? "u" : "du";
  return rows_times("pred", t.Phi, n, n, t.f + "x", "=", 2, w) +
         rows_times("pred", t.Gamma, n, m, du, "+=", 2, w) + "    for (i = 0; i < " + num(n) +
         "; ++i) " + t.f + "x[i] = pred[i];\n";
}

// innov = (y - y_op) - C x~; x~ += M innov.
std::string correct_exact(const Tables& t, Eigen::Index n, Eigen::Index q, int depth,
                          const CWriter& w) {
  const std::string in = indent(depth);
  return in + "for (i = 0; i < " + num(q) + "; ++i) {\n" + in + "  acc = " + w.lit(0.0) + ";\n" +
         in + "  for (j = 0; j < " + num(n) + "; ++j) acc += " + t.C + "[i * " + num(n) +
         " + j] * " + t.f + "x[j];\n" + in + "  innov[i] = y[i]" +
         (t.yo.empty() ? std::string() : " - " + t.yo + "[i]") + " - acc;\n" + in + "}\n" +
         rows_times(t.f + "x", t.M, n, q, "innov", "+=", depth, w);
}

// Single precision: d = (Phi - I)(x + c) + Gamma du, then x + c += d.
std::string predict_compensated(const Tables& t, Eigen::Index n, Eigen::Index m, const CWriter& w) {
  const std::string du = t.uo.empty() ? "u" : "du", N = num(n);
  return "    for (i = 0; i < " + N + "; ++i) {\n      acc = " + w.lit(0.0) +
         ";\n      for (j = 0; j < " + N + "; ++j) acc += " + t.Phi + "[i * " + N + " + j] * " +
         t.f + "x[j];\n      for (j = 0; j < " + N + "; ++j) acc += " + t.Phi + "[i * " + N +
         " + j] * " + t.f + "c[j];\n      for (j = 0; j < " + num(m) + "; ++j) acc += " + t.Gamma +
         "[i * " + num(m) + " + j] * " + du + "[j];\n      d[i] = acc;\n    }\n" +
         "    for (i = 0; i < " + N + "; ++i) " + t.add + "(&" + t.f + "x[i], &" + t.f +
         "c[i], d[i]);\n";
}

// Single precision: innov = ((y - y_op) - C x) - C c; x + c += M innov.
std::string correct_compensated(const Tables& t, Eigen::Index n, Eigen::Index q, int depth,
                                const CWriter& w) {
  const std::string in = indent(depth), N = num(n);
  return in + "for (i = 0; i < " + num(q) + "; ++i) {\n" + in + "  acc = " + w.lit(0.0) + ";\n" +
         in + "  lo = " + w.lit(0.0) + ";\n" + in + "  for (j = 0; j < " + N +
         "; ++j) acc += " + t.C + "[i * " + N + " + j] * " + t.f + "x[j];\n" + in +
         "  for (j = 0; j < " + N + "; ++j) lo += " + t.C + "[i * " + N + " + j] * " + t.f +
         "c[j];\n" + in + "  innov[i] = (y[i]" +
         (t.yo.empty() ? std::string() : " - " + t.yo + "[i]") + " - acc) - lo;\n" + in + "}\n" +
         in + "for (i = 0; i < " + N + "; ++i) {\n" + in + "  acc = " + w.lit(0.0) + ";\n" + in +
         "  for (j = 0; j < " + num(q) + "; ++j) acc += " + t.M + "[i * " + num(q) +
         " + j] * innov[j];\n" + in + "  " + t.add + "(&" + t.f + "x[i], &" + t.f +
         "c[i], acc);\n" + in + "}\n";
}

}  // namespace

ObserverCode emit_observer(const CodeModel& model, Eigen::Index n, Eigen::Index m, Eigen::Index q,
                           const Eigen::VectorXd& start, const std::string& id, CWriter& w) {
  if (!model.refusal.empty()) {
    throw CodegenError(CodegenError::Kind::kNotGenerated, "estimator: " + model.refusal);
  }
  if (model.kind != "linear_observer") {
    throw CodegenError(CodegenError::Kind::kNotGenerated,
                       "estimator '" + model.kind + "' has no code generator");
  }
  expect(model, "Phi", n, n);
  expect(model, "Gamma", n, m);
  expect(model, "C", q, n);
  expect(model, "M", n, q);
  expect(model, "x_op", n, 1);
  expect(model, "u_op", m, 1);
  expect(model, "y_op", q, 1);
  const double every = model.scalar("sensor_every");
  if (!(every >= 1.0 && every <= 1e9) || every != std::round(every)) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       "codegen: the estimator's sensor period is not a whole number of control "
                       "periods");
  }
  if (start.size() != 0 && (start.size() != n || !start.allFinite())) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       "codegen: the estimate's start needs " + num(n) + " finite entries");
  }
  const std::string& R = w.real();
  const bool single = w.single();
  Tables t;
  const Eigen::VectorXd x_op = model.table("x_op"), u_op = model.table("u_op"),
                        y_op = model.table("y_op");
  if (single) {
    const Eigen::MatrixXd& Phi = model.table("Phi");
    t.Phi = w.table(id + "_PhiI", Phi - Eigen::MatrixXd::Identity(n, n),
                    "the estimator's Phi - I, Phi = e^{A Ts}: the prediction's increment");
  } else {
    t.Phi = w.table(id + "_Phi", model.table("Phi"), "the estimator's Phi = e^{A Ts}");
  }
  t.Gamma =
      w.table(id + "_Gamma", model.table("Gamma"), "the estimator's Gamma, the ZOH input map");
  t.C = w.table(id + "_C", model.table("C"), "the sensors: y = C x");
  t.M = w.table(id + "_M", model.table("M"), "the estimator's correction gain M");
  if (!all_zero(x_op)) t.xo = w.table(id + "_x_op", x_op, "the estimator's x_op");
  if (!all_zero(u_op)) t.uo = w.table(id + "_u_op", u_op, "the estimator's u_op");
  if (!all_zero(y_op)) t.yo = w.table(id + "_y_op", y_op, "y_op = C x_op");
  // x~(0) = x^(0) - x_op, in double as the library's reset() takes it.
  const Eigen::VectorXd x0 = (start.size() == n ? start : Eigen::VectorXd::Zero(n)) - x_op;
  const std::string X0 =
      all_zero(x0) ? "" : w.table(id + "_x0", x0, "x~ at the start: the reset estimate - x_op");
  const long long k = static_cast<long long>(every);
  t.f = "st->" + id + "_";
  t.add = w.prefix() + "_" + id + "_add";
  const std::string& f = t.f;
  w.fields += "  " + R + " " + id + "_x[" + num(n) + "]; /* the estimate's deviation x~ */\n";
  if (single) {
    w.fields += "  " + R + " " + id + "_c[" + num(n) +
                "]; /* the rounding error x~ carries: x~ = " + id + "_x + " + id + "_c */\n";
  }
  w.fields += "  " + R + " " + id + "_y[" + num(q) + "]; /* the sensors' last reading */\n  int " +
              id + "_first; /* no sample yet: correct only */\n";
  if (k > 1) {
    w.fields += "  int " + id + "_count; /* control samples since the last reading, < " +
                std::to_string(k) + " */\n";
  }
  w.init += "  for (i = 0; i < " + num(n) + "; ++i) " + f +
            "x[i] = " + (X0.empty() ? w.lit(0.0) : X0 + "[i]") + ";\n";
  if (single)
    w.init += "  for (i = 0; i < " + num(n) + "; ++i) " + f + "c[i] = " + w.lit(0.0) + ";\n";
  w.init += "  for (i = 0; i < " + num(q) + "; ++i) " + f + "y[i] = " + w.lit(0.0) + ";\n  " + f +
            "first = 1;\n";
  if (k > 1) w.init += "  " + f + "count = 0;\n";
  const std::string fresh = k > 1 ? f + "count == 0" : "1";
  const int depth = k > 1 ? 2 : 1;
  std::string b = "  " + R + " " + (single ? "d" : "pred") + "[" + num(n) + "], innov[" + num(q) +
                  "], acc" + (single ? ", lo" : "") + ";\n";
  if (!t.uo.empty()) b += "  " + R + " du[" + num(m) + "];\n";
  b += "  int i, j;\n  if (!" + f + "first) {\n";
  if (!t.uo.empty())
    b += "    for (i = 0; i < " + num(m) + "; ++i) du[i] = u[i] - " + t.uo + "[i];\n";
  b += single ? predict_compensated(t, n, m, w) : predict_exact(t, n, m, w);
  b += "  }\n  " + f + "first = 0;\n";
  const std::string correct =
      indent(depth) + "for (i = 0; i < " + num(q) + "; ++i) " + f + "y[i] = y[i];\n" +
      (single ? correct_compensated(t, n, q, depth, w) : correct_exact(t, n, q, depth, w));
  if (k > 1) {
    b += "  if (" + fresh + ") {\n" + correct + "  }\n  if (++" + f +
         "count >= " + std::to_string(k) + ") " + f + "count = 0;\n";
  } else {
    b += correct;
  }
  const std::string offset = t.xo.empty() ? std::string() : " + " + t.xo + "[i]";
  b += "  for (i = 0; i < " + num(n) + "; ++i) x_hat[i] = " +
       (single ? (t.xo.empty() ? f + "x[i]" : "(" + f + "x[i]" + offset + ")") + " + " + f + "c[i]"
               : f + "x[i]" + offset) +
       ";\n";
  const std::string name = w.prefix() + "_" + id;
  if (single) {
    w.functions +=
        "/* hi + lo += d, the rounding error of the sum kept in lo (Knuth's two-sum). */\n"
        "static void " +
        t.add + "(" + R + "* hi, " + R + "* lo, " + R + " d) {\n  " + R +
        " b = d + *lo, s = *hi + b, v = s - *hi;\n  *lo = (*hi - (s - v)) + (b - v);\n"
        "  *hi = s;\n}\n\n";
  }
  w.functions +=
      "/* The linear observer: x~- = Phi x~ + Gamma (u - u_op) (not at the first sample);\n * at a "
      "sensor sample" +
      (k > 1 ? " (every " + std::to_string(k) + " samples)" : std::string()) +
      " x~ = x~- + M (y - y_op - C x~-); x^ = x~ + x_op." +
      (single ? "\n * In single precision x~ moves by increments, its rounding carried along "
                "(x~ = x + c),\n * so that a long memory does not gather the rounding of each "
                "sample."
              : "") +
      " */\nstatic void " + name + "(" + w.prefix() + "_state* st, const " + R + "* y, const " + R +
      "* u, " + R + "* x_hat) {\n" + b + "}\n\n";
  return {name, fresh, f + "y"};
}

}  // namespace smc::codegen::detail
