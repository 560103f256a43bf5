#pragma once
// The words of the generated files around the code: the header's interface, the README and the
// manifest (codegen.json). Internal to smc_codegen.

#include <smc/codegen/generate.h>
#include <string>
#include <vector>

#include "c_writer.h"

namespace smc::codegen::detail {

/// "a, b, c".
std::string names(const std::vector<std::string>& list);
/// The step's first argument: "x" (the states) or, under output feedback, "y".
std::string step_input(const ControllerSpec& spec);
/// The comment that opens PREFIX.h and PREFIX.c: what generated them, from what.
std::string banner(const ControllerSpec& spec, const Target& t);
/// PREFIX.h: the sizes, the fault codes, the state struct (w.fields), init and step. Under
/// output feedback also the measured outputs and the sensor period in control periods.
std::string header_text(const ControllerSpec& spec, const Target& t, const CWriter& w,
                        long long sensor_every);
/// README.md: the files, the use of the step, the build.
std::string readme_text(const ControllerSpec& spec, const Target& t, const CWriter& w);
/// codegen.json: what read_folder() reads back ("measured" only under output feedback).
std::string manifest_text(const ControllerSpec& spec, const Target& t);

}  // namespace smc::codegen::detail
