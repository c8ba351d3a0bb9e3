#pragma once
// Errors in scenario files: every problem found in a file, each naming the key (dotted path),
// where it is (line:column when known) and why it is wrong.
#include <stdexcept>
#include <string>
#include <vector>

namespace spinhold::scenario {

/// One problem in a scenario file. line/column are 1-based; 0 means unknown.
struct Diagnostic {
  std::string key;     ///< dotted path, e.g. "body.box[1].density_kgpm3"; empty for the file
  int line{0};
  int column{0};
  std::string reason;  ///< e.g. "must be positive (got -3)"
};

/// Formats one diagnostic as "file:line:column: key: reason" (omitting unknown parts).
std::string format_diagnostic(const std::string& file, const Diagnostic& d);

/// Thrown by the scenario loader when a file cannot be read, is not valid TOML, or does not
/// describe a valid scenario. what() lists every diagnostic, one per line.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::vector<Diagnostic> diagnostics);
  const std::string& file() const { return file_; }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::string file_;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace spinhold::scenario
