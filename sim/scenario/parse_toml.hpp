#pragma once
// TOML text to a tree, a syntax error reported as the scenario files' errors are
// (file:line:column: malformed TOML: why). Shared by the scenario and campaign readers.
#include <string>
#include <string_view>

#include "sim/toml/toml.hpp"

namespace spinhold::scenario {

/// Throws ScenarioError (sim/scenario/error.hpp) with the position and reason of a syntax error.
toml::table parse_toml(std::string_view text, const std::string& source_name);

}  // namespace spinhold::scenario
