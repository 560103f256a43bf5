#pragma once
/// @file components_report.h
/// `smc components`: every family of components with its members and their parameters, from
/// the components' own descriptions.

#include <nlohmann/json.hpp>
#include <ostream>

namespace smc::report {

/// Every family: {"families": [{"family", "section", "key", "default", "members": [{"name",
/// "summary", "parameters": [{"name", "kind", "accepts", "unit", "description", "default",
/// "required"}]}]}]}.
nlohmann::json components_json();

/// The same as a text listing.
void print_components(std::ostream& out);

/// The same as the manual's page docs/reference/components.md (Markdown: a section per family,
/// a table of parameters per member), which a test keeps equal to this output.
void print_components_markdown(std::ostream& out);

}  // namespace smc::report
