#pragma once
// The pieces of the generated C file as they are written, and the C spelling of numbers and
// tables in the target precision. Internal to smc_codegen.

#include <smc/codegen/generate.h>
#include <Eigen/Core>
#include <set>
#include <string>

namespace smc::codegen::detail {

class CWriter {
 public:
  explicit CWriter(const Target& target);

  const std::string& prefix() const { return target_.prefix; }
  /// The prefix in capitals, for macros (PREFIX_TS, PREFIX_OK, ...).
  std::string macro() const;
  bool single() const { return target_.real == Real::kFloat; }
  /// The real type's name, PREFIX_real.
  const std::string& real() const { return real_; }
  /// A literal of the target precision that reads back to the value rounded to it.
  std::string lit(double v) const;
  /// A libm function in the target precision ("sqrt" → "sqrtf"), noted as used.
  std::string libm(const std::string& name);
  const std::set<std::string>& libm_used() const { return libm_; }

  /// The statements of target += value. In single precision a compensated (Kahan) sum with
  /// its carry in `carry` (a state member the caller declares and zeroes), so that an integral
  /// of many small steps keeps float's precision instead of losing a digit per thousand steps;
  /// double adds plainly, as the library does.
  std::string add_to(const std::string& target, const std::string& carry,
                     const std::string& value) const;

  /// `static const PREFIX_real PREFIX_<name>[rows * cols]`, row-major, into tables(); nothing
  /// for an empty matrix. Returns the C name.
  std::string table(const std::string& name, const Eigen::MatrixXd& value,
                    const std::string& comment = "");
  /// The same for several matrices of one size: `[count][rows * cols]`.
  std::string tables(const std::string& name, const std::vector<Eigen::MatrixXd>& values,
                     const std::string& comment = "");

  std::string tables_text;      ///< File-scope constants.
  std::string fields;           ///< Members of PREFIX_state.
  std::string init;             ///< Statements of PREFIX_init (st is the state).
  std::string functions;        ///< Static functions, in dependency order.
  bool uses_sign = false;       ///< A law calls PREFIX_sign().
  bool uses_unit_gain = false;  ///< A law calls PREFIX_unit_gain().

 private:
  std::string values(const Eigen::MatrixXd& value) const;
  Target target_;
  std::string real_;
  std::set<std::string> libm_;
};

/// True when every entry of v is zero (or v is empty): an offset that costs nothing.
bool all_zero(const Eigen::MatrixXd& v);

/// The C spelling of a size or an index.
inline std::string num(Eigen::Index v) {
  return std::to_string(v);
}

/// `prefix` in capitals, for macros (PREFIX_TS, PREFIX_OK, ...).
std::string upper(const std::string& prefix);

/// "  " repeated `depth` times.
std::string indent(int depth);

}  // namespace smc::codegen::detail
