#include "config_overrides.h"

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "convert.h"

#include <smc/compose/config_json.h>

namespace smc::python {

namespace {

// One edit of the configuration, from a keyword argument or an entry of its dict.
struct Edit {
  enum class Kind { kSet, kReplace, kMakeTable, kRemove };
  std::string key;
  Kind kind;
  py::object value;
};

void collect(const std::string& key, py::handle value, std::vector<Edit>& edits) {
  if (value.is_none()) {
    edits.push_back({key, Edit::Kind::kRemove, py::none()});
  } else if (py::hasattr(value, "_smc_replace")) {
    edits.push_back({key, Edit::Kind::kReplace, py::object(value.attr("table"))});
  } else if (py::isinstance<py::dict>(value)) {
    const py::dict dict = py::reinterpret_borrow<py::dict>(value);
    if (dict.empty()) edits.push_back({key, Edit::Kind::kMakeTable, py::dict()});
    for (const auto& [name, item] : dict) {
      if (!py::isinstance<py::str>(name)) {
        throw ConfigError("keyword argument " + key + ": the key " + std::string(py::repr(name)) +
                          " is not a string; configuration keys are strings");
      }
      collect(key + "." + name.cast<std::string>(), item, edits);
    }
  } else {
    edits.push_back({key, Edit::Kind::kSet, py::reinterpret_borrow<py::object>(value)});
  }
}

bool inside(const std::string& inner, const std::string& outer) {
  return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
         (inner[outer.size()] == '.' || inner[outer.size()] == '[');
}

// Two removals, or two settings, of one key (or of a key and a key inside it) would depend on
// the order of the arguments: refused.
void refuse_overlaps(const std::vector<Edit>& edits) {
  const auto removes = [](const Edit& e) { return e.kind == Edit::Kind::kRemove; };
  for (std::size_t i = 0; i < edits.size(); ++i) {
    for (std::size_t j = i + 1; j < edits.size(); ++j) {
      const Edit& a = edits[i];
      const Edit& b = edits[j];
      if (removes(a) != removes(b) || a.kind == Edit::Kind::kMakeTable ||
          b.kind == Edit::Kind::kMakeTable) {
        continue;
      }
      if (a.key == b.key) {
        throw ConfigError("keyword arguments: " + a.key +
                          " is given twice (by its dotted key and inside a dict, say); give it "
                          "once");
      }
      const bool nested = inside(b.key, a.key);
      if (nested || inside(a.key, b.key)) {
        const std::string& outer = nested ? a.key : b.key;
        const std::string& inner = nested ? b.key : a.key;
        throw ConfigError("keyword arguments: " + inner + " is inside " + outer +
                          ", which is given too, so the one would overwrite the other; give " +
                          inner + " inside " + outer + "'s dict");
      }
    }
  }
}

std::string type_name(py::handle value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

// A value that is not a table would drop the table at `key`, and all it holds.
[[noreturn]] void refuse_dropping(const std::string& key, const std::vector<std::string>& keys,
                                  py::handle value) {
  std::string python_key = key;
  for (std::size_t at = python_key.find('.'); at != std::string::npos;
       at = python_key.find('.', at + 2)) {
    python_key.replace(at, 1, "__");
  }
  const bool has_plugin = std::find(keys.begin(), keys.end(), "plugin") != keys.end();
  const std::string first = has_plugin || keys.empty() ? "plugin" : keys.front();
  throw ConfigError(
      "keyword argument " + key + ": [" + key + "] is a table" +
      (keys.empty() ? std::string() : " (" + join(keys) + ")") + ", and a value of type " +
      type_name(value) + " would replace it and drop them; set one of its keys (" + python_key +
      "__" + first + "=...), give a dict to merge into it (" + python_key + "={\"" + first +
      "\": ...}), or smc.replace({...}) to replace it whole" +
      (key == "plant" ? "; a Python plant class is given as plant=MyPlant" : std::string()));
}

}  // namespace

void apply_overrides(compose::Config& config, py::handle overrides) {
  std::vector<Edit> edits;
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(overrides)) {
    collect(key.cast<std::string>(), value, edits);
  }
  refuse_overlaps(edits);
  // As the command line: every removal (--unset) before any setting (--set).
  for (const Edit& edit : edits) {
    if (edit.kind == Edit::Kind::kRemove) config.remove_key(edit.key);
  }
  for (const Edit& edit : edits) {
    if (edit.kind == Edit::Kind::kRemove) continue;
    const std::optional<std::vector<std::string>> table = compose::table_keys(config, edit.key);
    if (edit.kind == Edit::Kind::kMakeTable && table) continue;
    if (edit.kind == Edit::Kind::kSet && table) refuse_dropping(edit.key, *table, edit.value);
    compose::set_json(config, edit.key, to_json(edit.value, edit.key),
                      "keyword argument " + edit.key);
  }
}

}  // namespace smc::python
