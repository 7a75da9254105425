// ConfigTable on toml++ (which throws on parse errors: caught here, at the edge).
#include "ramanbench/base/config_table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench {
namespace {

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

}  // namespace

ConfigTable::ConfigTable(const ConfigDocument* doc, const toml::table* table, std::string path)
    : doc_(doc), table_(table), path_(std::move(path)) {}

const toml::node* ConfigTable::get(std::string_view key) const { return table_->get(key); }

std::string ConfigTable::dotted(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

int ConfigTable::line_of(std::string_view key) const {
  if (const auto* n = get(key)) return static_cast<int>(n->source().begin.line);
  return static_cast<int>(table_->source().begin.line);
}

Error ConfigTable::error_at(std::string_view key, std::string_view message) const {
  const int line = line_of(key);
  const std::string where = line > 0 ? fmt::format("{}:{}", doc_->source_name(), line) : doc_->source_name();
  if (key.empty()) return Error{Errc::invalid_argument, fmt::format("{}: [{}]: {}", where, path_, message)};
  return Error{Errc::invalid_argument, fmt::format("{}: key '{}': {}", where, dotted(key), message)};
}

bool ConfigTable::has(std::string_view key) const { return get(key) != nullptr; }

std::vector<std::string> ConfigTable::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

Result<void> ConfigTable::allow_only(std::initializer_list<std::string_view> known) const {
  for (const auto& [k, v] : *table_) {
    bool ok = false;
    for (auto name : known) ok = ok || k.str() == name;
    if (!ok) {
      std::string list;
      for (auto name : known) list += (list.empty() ? "" : ", ") + std::string(name);
      return tl::unexpected(error_at(k.str(), fmt::format("unknown key (expected one of: {})", list)));
    }
  }
  return {};
}

Result<std::optional<double>> ConfigTable::number(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<double>{};
  double v = 0;
  if (const auto* f = n->as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    return tl::unexpected(error_at(key, fmt::format("expected a number, found {}", type_name(*n))));
  }
  if (!std::isfinite(v)) return tl::unexpected(error_at(key, "must be a finite number"));
  return std::optional<double>{v};
}

Result<double> ConfigTable::number_or(std::string_view key, double fallback) const {
  auto v = number(key);
  if (!v) return tl::unexpected(v.error());
  return v->value_or(fallback);
}

Result<double> ConfigTable::required_number(std::string_view key) const {
  auto v = number(key);
  if (!v) return tl::unexpected(v.error());
  if (!*v) return tl::unexpected(error_at(key, "is required"));
  return **v;
}

Result<std::optional<long long>> ConfigTable::integer(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<long long>{};
  if (const auto* i = n->as_integer()) return std::optional<long long>{i->get()};
  return tl::unexpected(error_at(key, fmt::format("expected an integer, found {}", type_name(*n))));
}

Result<long long> ConfigTable::integer_or(std::string_view key, long long fallback) const {
  auto v = integer(key);
  if (!v) return tl::unexpected(v.error());
  return v->value_or(fallback);
}

Result<std::optional<bool>> ConfigTable::boolean(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<bool>{};
  if (const auto* b = n->as_boolean()) return std::optional<bool>{b->get()};
  return tl::unexpected(error_at(key, fmt::format("expected true or false, found {}", type_name(*n))));
}

Result<bool> ConfigTable::boolean_or(std::string_view key, bool fallback) const {
  auto v = boolean(key);
  if (!v) return tl::unexpected(v.error());
  return v->value_or(fallback);
}

Result<std::optional<std::string>> ConfigTable::string(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<std::string>{};
  if (const auto* s = n->as_string()) return std::optional<std::string>{s->get()};
  return tl::unexpected(error_at(key, fmt::format("expected a string, found {}", type_name(*n))));
}

Result<std::string> ConfigTable::string_or(std::string_view key, std::string fallback) const {
  auto v = string(key);
  if (!v) return tl::unexpected(v.error());
  return v->value_or(std::move(fallback));
}

Result<std::string> ConfigTable::required_string(std::string_view key) const {
  auto v = string(key);
  if (!v) return tl::unexpected(v.error());
  if (!*v) return tl::unexpected(error_at(key, "is required"));
  return **v;
}

Result<std::optional<std::vector<double>>> ConfigTable::number_array(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<std::vector<double>>{};
  const auto* a = n->as_array();
  if (!a) return tl::unexpected(error_at(key, fmt::format("expected an array of numbers, found {}", type_name(*n))));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto& e = (*a)[i];
    if (const auto* f = e.as_floating_point()) {
      out.push_back(f->get());
    } else if (const auto* iv = e.as_integer()) {
      out.push_back(static_cast<double>(iv->get()));
    } else {
      return tl::unexpected(error_at(key, fmt::format("element {} is {}, expected a number", i, type_name(e))));
    }
    if (!std::isfinite(out.back())) return tl::unexpected(error_at(key, fmt::format("element {} is not finite", i)));
  }
  return std::optional<std::vector<double>>{std::move(out)};
}

Result<std::optional<std::vector<std::string>>> ConfigTable::string_array(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<std::vector<std::string>>{};
  const auto* a = n->as_array();
  if (!a) return tl::unexpected(error_at(key, fmt::format("expected an array of strings, found {}", type_name(*n))));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* s = (*a)[i].as_string();
    if (!s)
      return tl::unexpected(error_at(key, fmt::format("element {} is {}, expected a string", i, type_name((*a)[i]))));
    out.push_back(s->get());
  }
  return std::optional<std::vector<std::string>>{std::move(out)};
}

Result<std::optional<ConfigTable>> ConfigTable::table(std::string_view key) const {
  const auto* n = get(key);
  if (!n) return std::optional<ConfigTable>{};
  const auto* t = n->as_table();
  if (!t) return tl::unexpected(error_at(key, fmt::format("expected a table, found {}", type_name(*n))));
  return std::optional<ConfigTable>{ConfigTable(doc_, t, dotted(key))};
}

Result<std::vector<ConfigTable>> ConfigTable::table_array(std::string_view key) const {
  std::vector<ConfigTable> out;
  const auto* n = get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a)
    return tl::unexpected(
        error_at(key, fmt::format("expected an array of tables ([[{}]]), found {}", key, type_name(*n))));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* t = (*a)[i].as_table();
    if (!t) return tl::unexpected(error_at(key, fmt::format("element {} is not a table", i)));
    out.emplace_back(doc_, t, fmt::format("{}[{}]", dotted(key), i));
  }
  return out;
}

ConfigDocument::ConfigDocument() = default;
ConfigDocument::~ConfigDocument() = default;

Result<std::shared_ptr<ConfigDocument>> ConfigDocument::parse(std::string_view text, std::string source_name) {
  std::shared_ptr<ConfigDocument> doc(new ConfigDocument());
  doc->source_name_ = std::move(source_name);
  try {
    doc->table_ = std::make_unique<toml::table>(toml::parse(text, doc->source_name_));
  } catch (const toml::parse_error& e) {
    return fail(Errc::parse_error, fmt::format("{}:{}:{}: {}", doc->source_name_, e.source().begin.line,
                                               e.source().begin.column, e.description()));
  }
  return doc;
}

Result<std::shared_ptr<ConfigDocument>> ConfigDocument::load(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse(*text, path.string());
}

ConfigTable ConfigDocument::root() const { return ConfigTable(this, table_.get(), ""); }

}  // namespace ramanbench
