// Checked reading of TOML configuration (pipelines, plans, scenarios, device profiles):
// every error names the file, the line and the dotted key; unknown keys are errors, so a
// typo never silently falls back to a default.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace ramanbench {

class ConfigDocument;

// A view of one TOML table inside a ConfigDocument.
class ConfigTable {
 public:
  ConfigTable(const ConfigDocument* doc, const toml::table* table, std::string path);

  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] std::vector<std::string> keys() const;
  [[nodiscard]] const std::string& path() const { return path_; }  // "baseline", "signal.state"

  // Errors unless every key of this table is in `known`.
  Result<void> allow_only(std::initializer_list<std::string_view> known) const;

  Result<std::optional<double>> number(std::string_view key) const;
  Result<double> number_or(std::string_view key, double fallback) const;
  Result<double> required_number(std::string_view key) const;
  Result<std::optional<long long>> integer(std::string_view key) const;
  Result<long long> integer_or(std::string_view key, long long fallback) const;
  Result<std::optional<bool>> boolean(std::string_view key) const;
  Result<bool> boolean_or(std::string_view key, bool fallback) const;
  Result<std::optional<std::string>> string(std::string_view key) const;
  Result<std::string> string_or(std::string_view key, std::string fallback) const;
  Result<std::string> required_string(std::string_view key) const;
  Result<std::optional<std::vector<double>>> number_array(std::string_view key) const;
  Result<std::optional<std::vector<std::string>>> string_array(std::string_view key) const;
  Result<std::optional<ConfigTable>> table(std::string_view key) const;
  // An array of tables ([[sample]]), each as a ConfigTable.
  Result<std::vector<ConfigTable>> table_array(std::string_view key) const;

  // "file.toml:12: key 'baseline.lam': MESSAGE" (line of the key, else of the table).
  [[nodiscard]] Error error_at(std::string_view key, std::string_view message) const;
  [[nodiscard]] int line_of(std::string_view key) const;  // 0 when unknown

 private:
  [[nodiscard]] const toml::node* get(std::string_view key) const;
  [[nodiscard]] std::string dotted(std::string_view key) const;

  const ConfigDocument* doc_;
  const toml::table* table_;
  std::string path_;
};

// A parsed TOML file. Parse errors name the file, line and column.
class ConfigDocument {
 public:
  static Result<std::shared_ptr<ConfigDocument>> parse(std::string_view text, std::string source_name);
  static Result<std::shared_ptr<ConfigDocument>> load(const std::filesystem::path& path);
  ~ConfigDocument();
  ConfigDocument(const ConfigDocument&) = delete;
  ConfigDocument& operator=(const ConfigDocument&) = delete;

  [[nodiscard]] ConfigTable root() const;
  [[nodiscard]] const std::string& source_name() const { return source_name_; }

 private:
  ConfigDocument();
  std::unique_ptr<toml::table> table_;
  std::string source_name_;
};

}  // namespace ramanbench
