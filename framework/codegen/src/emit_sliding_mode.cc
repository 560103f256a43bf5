// The sliding-mode controller in C, unscheduled or gain-scheduled, as
// sim/sliding_mode_controller.cc flies it: u = u_op + L x̃ + F r̃ + W ψ(s).

#include <smc/base/error.h>

#include "emit_parts.h"

namespace smc::codegen::detail {

namespace {

// xt = x − x_op (or x), rt = r − r_op (or r), from the named offset tables.
std::string deviations(const Sizes& z, bool x_op, bool r_op, const std::string& xo,
                       const std::string& ro) {
  std::string text = "  for (i = 0; i < " + num(z.n) + "; ++i) xt[i] = x[i]" +
                     (x_op ? " - " + xo + "[i]" : std::string()) + ";\n";
  if (z.p > 0) {
    text += "  for (i = 0; i < " + num(z.p) + "; ++i) rt[i] = r[i]" +
            (r_op ? " - " + ro + "[i]" : std::string()) + ";\n";
  }
  return text;
}

std::vector<Eigen::MatrixXd> each(const CodeModel& model, const std::string& name,
                                  std::size_t points) {
  std::vector<Eigen::MatrixXd> list;
  for (std::size_t k = 0; k < points; ++k) list.push_back(model.table(name + std::to_string(k)));
  return list;
}

bool any_nonzero(const std::vector<Eigen::MatrixXd>& list) {
  for (const Eigen::MatrixXd& v : list) {
    if (!all_zero(v)) return true;
  }
  return false;
}

}  // namespace

std::string emit_sliding_mode(const CodeModel& model, const Sizes& z, const std::string& name,
                              CWriter& w) {
  const std::string& R = w.real();
  const std::size_t points = static_cast<std::size_t>(model.table("sigma").size());
  const bool on_error = model.scalar("on_error") != 0.0;
  const LawCode law = emit_law(model.parts.at(0), z.ns, name + "_law", w);
  const Eigen::Index cols = z.n + z.p, rows = z.ns + z.m;
  std::string body =
      "  " + R + " xt[" + num(z.n) + "], y[" + num(rows) + "], psi[" + num(z.ns) + "], acc;\n";
  if (z.p > 0) body += "  " + R + " rt[" + num(z.p) + "];\n";
  body += "  int i, j;\n";
  const auto x_op = each(model, "x_op", points), u_op = each(model, "u_op", points),
             r_op = each(model, "r_op", points);
  const bool has_x = any_nonzero(x_op), has_u = any_nonzero(u_op), has_r = any_nonzero(r_op);
  std::string K, W, xo, uo, ro;
  // In single precision the tracked states and their commands are large where their difference
  // is small: the product runs on the error e = x~ - X_ss r~ (exact in float when x and r are
  // close) and r~, y = [G; L] e + [G X_ss (0 on the error); F + L X_ss] r~, instead of on x~
  // and r~ whose terms cancel. Double keeps the library's order, bit for bit.
  const Eigen::MatrixXd& X_ss0 = model.table("X_ss0");
  const bool error_form =
      w.single() && points == 1 && z.p > 0 && X_ss0.rows() == z.n && X_ss0.cols() == z.p;
  std::string X;
  if (error_form) {
    Eigen::MatrixXd Ke = model.table("K");
    const Eigen::MatrixXd& G0 = model.table("G0");
    Ke.topRightCorner(z.ns, z.p) =
        on_error ? Eigen::MatrixXd::Zero(z.ns, z.p) : Eigen::MatrixXd(G0 * X_ss0);
    Ke.bottomRightCorner(z.m, z.p) = model.table("F0") + model.table("L0") * X_ss0;
    K = w.table(name + "_K", Ke, "[s; L x~ + F r~] = K [e; r~], e = x~ - X_ss r~");
    X = w.table(name + "_X_ss", X_ss0, "X_ss, the steady state per unit command");
    W = w.table(name + "_W", model.table("W0"), "W = (G B)^-1");
    if (has_x) xo = w.table(name + "_x_op", model.table("x_op0"), "the operating state");
    if (has_u) uo = w.table(name + "_u_op", model.table("u_op0"), "the operating input");
    if (has_r) ro = w.table(name + "_r_op", model.table("r_op0"), "the operating command");
  } else if (points == 1) {
    K = w.table(name + "_K", model.table("K"), "[s; L x~ + F r~] = K [x~; r~]");
    W = w.table(name + "_W", model.table("W0"), "W = (G B)^-1");
    if (has_x) xo = w.table(name + "_x_op", model.table("x_op0"), "the operating state");
    if (has_u) uo = w.table(name + "_u_op", model.table("u_op0"), "the operating input");
    if (has_r) ro = w.table(name + "_r_op", model.table("r_op0"), "the operating command");
  } else {
    // The gains at sigma: blended between the two points around it, held outside; the stack
    // K = [G, -G X_ss; L, F] rebuilt from the blend as the library does.
    const std::string sig =
        w.table(name + "_sigma", model.table("sigma"), "the scheduling variable at each point");
    const std::string last = num(static_cast<Eigen::Index>(points) - 1);
    const double by_ref = model.scalar("schedule_on_reference");
    const std::string sigma =
        by_ref != 0.0 ? "r[0]"
                      : "x[" + num(static_cast<Eigen::Index>(model.scalar("schedule_state"))) + "]";
    body += "  " + R + " sigma = " + sigma + ", wb = " + w.lit(0.0) + ", wa;\n  int k = 0, kb;\n";
    body += "  " + R + " G[" + num(z.ns * z.n) + "], L[" + num(z.m * z.n) + "], W[" +
            num(z.m * z.ns) + "], K[" + num(rows * cols) + "];\n";
    if (z.p > 0) {
      body += "  " + R + " F[" + num(z.m * z.p) + "], X[" + num(z.n * z.p) + "];\n";
    }
    if (has_x) body += "  " + R + " xo[" + num(z.n) + "];\n";
    if (has_u) body += "  " + R + " uo[" + num(z.m) + "];\n";
    if (has_r) body += "  " + R + " ro[" + num(z.p) + "];\n";
    body += "  if (sigma >= " + sig + "[" + last + "]) {\n    k = " + last +
            ";\n  } else if (sigma > " + sig + "[0]) {\n    while (sigma >= " + sig +
            "[k + 1]) ++k;\n    wb = (sigma - " + sig + "[k]) / (" + sig + "[k + 1] - " + sig +
            "[k]);\n  }\n  kb = k < " + last + " ? k + 1 : k;\n  wa = " + w.lit(1.0) + " - wb;\n";
    const auto blend = [&](const std::string& local, const std::string& table_name,
                           const std::vector<Eigen::MatrixXd>& list, const std::string& comment) {
      const std::string t = w.tables(name + "_" + table_name, list, comment);
      const std::string size = num(list.front().size());
      body += "  for (i = 0; i < " + size + "; ++i) " + local + "[i] = wa * " + t +
              "[k][i] + wb * " + t + "[kb][i];\n";
    };
    blend("G", "G", each(model, "G", points), "the surface G at each point");
    blend("L", "L", each(model, "L", points), "the linear part L at each point");
    blend("W", "W", each(model, "W", points), "W = (G B)^-1 at each point");
    if (z.p > 0) {
      blend("F", "F", each(model, "F", points), "the feedforward F at each point");
      blend("X", "X_ss", each(model, "X_ss", points), "X_ss at each point");
    }
    if (has_x) blend("xo", "x_op", x_op, "the operating state at each point");
    if (has_u) blend("uo", "u_op", u_op, "the operating input at each point");
    if (has_r) blend("ro", "r_op", r_op, "the operating command at each point");
    // K = [G, C; L, F], C = -(G X_ss) on the error, 0 on the state.
    const std::string C = num(cols);
    body += "  for (i = 0; i < " + num(z.ns) + "; ++i) {\n    for (j = 0; j < " + num(z.n) +
            "; ++j) K[i * " + C + " + j] = G[i * " + num(z.n) + " + j];\n";
    if (z.p > 0) {
      body += "    for (j = 0; j < " + num(z.p) + "; ++j) {\n";
      if (on_error) {
        body += "      int l;\n      acc = " + w.lit(0.0) + ";\n      for (l = 0; l < " + num(z.n) +
                "; ++l) acc += G[i * " + num(z.n) + " + l] * X[l * " + num(z.p) +
                " + j];\n      K[i * " + C + " + " + num(z.n) + " + j] = -acc;\n";
      } else {
        body += "      K[i * " + C + " + " + num(z.n) + " + j] = " + w.lit(0.0) + ";\n";
      }
      body += "    }\n";
    }
    body += "  }\n  for (i = 0; i < " + num(z.m) + "; ++i) {\n    for (j = 0; j < " + num(z.n) +
            "; ++j) K[(" + num(z.ns) + " + i) * " + C + " + j] = L[i * " + num(z.n) + " + j];\n";
    if (z.p > 0) {
      body += "    for (j = 0; j < " + num(z.p) + "; ++j) K[(" + num(z.ns) + " + i) * " + C +
              " + " + num(z.n) + " + j] = F[i * " + num(z.p) + " + j];\n";
    }
    body += "  }\n";
    K = "K";
    W = "W";
    xo = "xo";
    uo = "uo";
    ro = "ro";
  }
  body += "  (void)r;\n  (void)st;\n" + deviations(z, has_x, has_r, xo, ro);
  if (error_form) {
    body += "  for (i = 0; i < " + num(z.n) + "; ++i) {\n    acc = " + w.lit(0.0) +
            ";\n    for (j = 0; j < " + num(z.p) + "; ++j) acc += " + X + "[i * " + num(z.p) +
            " + j] * rt[j];\n    xt[i] -= acc;\n  }\n";
  }
  body += "  for (i = 0; i < " + num(rows) + "; ++i) {\n    acc = " + w.lit(0.0) +
          ";\n    for (j = 0; j < " + num(z.n) + "; ++j) acc += " + K + "[i * " + num(cols) +
          " + j] * xt[j];\n";
  if (z.p > 0) {
    body += "    for (j = 0; j < " + num(z.p) + "; ++j) acc += " + K + "[i * " + num(cols) + " + " +
            num(z.n) + " + j] * rt[j];\n";
  }
  body += "    y[i] = acc;\n  }\n  for (i = 0; i < " + num(z.ns) + "; ++i) s[i] = y[i];\n";
  body += law.psi;
  body += "  for (j = 0; j < " + num(z.m) + "; ++j) {\n    acc = " + w.lit(0.0) +
          ";\n    for (i = 0; i < " + num(z.ns) + "; ++i) acc += " + W + "[j * " + num(z.ns) +
          " + i] * psi[i];\n    u[j] = y[" + num(z.ns) + " + j] + acc;\n" +
          (has_u ? "    u[j] += " + uo + "[j];\n" : std::string()) + "  }\n";
  body += law.advance;
  w.functions +=
      "/* " + model.kind + ": u = u_op + L x~ + F r~ + W psi(s)" +
      (points > 1 ? ", gains scheduled over " + std::to_string(points) + " points" : "") +
      ". */\nstatic void " + w.prefix() + "_" + name + "(" + w.prefix() + "_state* st, const " + R +
      "* x, const " + R + "* r, " + R + "* u, " + R + "* s) {\n" + body + "}\n\n";
  return w.prefix() + "_" + name;
}

}  // namespace smc::codegen::detail
