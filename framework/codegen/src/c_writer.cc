// Numbers and tables in C.

#include "c_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace smc::codegen::detail {

CWriter::CWriter(const Target& target) : target_(target), real_(target.prefix + "_real") {}

std::string upper(const std::string& prefix) {
  std::string m = prefix;
  for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return m;
}

std::string CWriter::macro() const {
  return upper(target_.prefix);
}

std::string CWriter::lit(double v) const {
  char buffer[64];
  if (single()) {
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(static_cast<float>(v)));
  } else {
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
  }
  std::string text = buffer;
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  if (single()) text += "f";
  return text;
}

std::string CWriter::libm(const std::string& name) {
  const std::string spelled = single() ? name + "f" : name;
  libm_.insert(spelled);
  return spelled;
}

std::string CWriter::values(const Eigen::MatrixXd& value) const {
  std::string text;
  std::size_t line = 0;
  for (Eigen::Index i = 0; i < value.rows(); ++i) {
    for (Eigen::Index j = 0; j < value.cols(); ++j) {
      const std::string item = lit(value(i, j)) + ",";
      if (line + item.size() + 1 > 96) {
        text += "\n ";
        line = 1;
      }
      text += " " + item;
      line += item.size() + 1;
    }
  }
  return text;
}

std::string CWriter::table(const std::string& name, const Eigen::MatrixXd& value,
                           const std::string& comment) {
  const std::string c_name = prefix() + "_" + name;
  if (value.size() == 0) return c_name;
  if (!comment.empty()) tables_text += "/* " + comment + " */\n";
  tables_text += "static const " + real_ + " " + c_name + "[" + std::to_string(value.size()) +
                 "] = {" + values(value) + "\n};\n";
  return c_name;
}

std::string CWriter::tables(const std::string& name, const std::vector<Eigen::MatrixXd>& list,
                            const std::string& comment) {
  const std::string c_name = prefix() + "_" + name;
  if (list.empty() || list.front().size() == 0) return c_name;
  if (!comment.empty()) tables_text += "/* " + comment + " */\n";
  tables_text += "static const " + real_ + " " + c_name + "[" + std::to_string(list.size()) + "][" +
                 std::to_string(list.front().size()) + "] = {\n";
  for (const Eigen::MatrixXd& value : list) tables_text += " {" + values(value) + "\n },\n";
  tables_text += "};\n";
  return c_name;
}

std::string CWriter::add_to(const std::string& target, const std::string& carry,
                            const std::string& value) const {
  if (!single()) return "      " + target + " += " + value + ";\n";
  return "      {\n        " + real_ + " y_ = " + value + " - " + carry + ", t_ = " + target +
         " + y_;\n        " + carry + " = (t_ - " + target + ") - y_;\n        " + target +
         " = t_;\n      }\n";
}

bool all_zero(const Eigen::MatrixXd& v) {
  return v.size() == 0 || (v.array() == 0.0).all();
}

std::string indent(int depth) {
  return std::string(static_cast<std::size_t>(2 * depth), ' ');
}

}  // namespace smc::codegen::detail
