#pragma once
// The catalogue's results as a report: a console table, a Markdown table or JSON for one law, or one
// Markdown table with a column per registered law (docs/verification.md is made from it).
#include <functional>
#include <string>
#include <vector>

#include "catalogue/catalogue.hpp"

namespace dem::verification {

enum class ReportFormat { table, markdown, json };

// Runs the catalogue's groups (all when `groups` is empty) for one law, writing the report through
// `write` (a piece of text at a time, as the cases finish). Returns the number of failed cases.
int report_law(const AnyLaw& law, const std::string& law_name, const std::vector<std::string>& groups,
               ReportFormat format, const std::function<void(const std::string&)>& write);

// The whole catalogue for every registered law in one Markdown table. Returns the number of failed cases.
// The whole catalogue, a column per registered law and then one per law of `extra` (plug-ins).
int report_all_laws_markdown(const std::function<void(const std::string&)>& write, const std::vector<AnyLaw>& extra = {});

}  // namespace dem::verification
