#include "tools/config/param_docs.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace zenith::config::params {

std::string docs_table(const std::vector<DocRow>& rows) {
  std::string out = "| key | unit / range | default | meaning |\n|---|---|---|---|\n";
  for (const DocRow& row : rows) {
    out += fmt::format("| `{}` | {} | {} | {} |\n", row.key, row.unit_range, row.default_text,
                       row.meaning);
  }
  return out;
}

std::string replace_between(std::string_view text, std::string_view begin, std::string_view end,
                            std::string_view content) {
  const auto line_at = [&](std::string_view marker, std::size_t from) {
    std::size_t at = from;
    while ((at = text.find(marker, at)) != std::string_view::npos) {
      const bool starts = at == 0 || text[at - 1] == '\n';
      const std::size_t after = at + marker.size();
      if (starts && (after == text.size() || text[after] == '\n')) return at;
      at = after;
    }
    throw std::runtime_error(fmt::format("no line {:?}", marker));
  };
  const std::size_t b = line_at(begin, 0) + begin.size() + 1;
  const std::size_t e = line_at(end, b);
  return fmt::format("{}{}{}", text.substr(0, b), content, text.substr(e));
}

std::string markdown_begin(std::string_view name) {
  return fmt::format("<!-- generated from the parameter tables: {} -->", name);
}
std::string markdown_end(std::string_view name) {
  return fmt::format("<!-- end of the generated {} -->", name);
}
std::string yaml_begin(std::string_view name) {
  return fmt::format("# generated from the parameter tables: {}", name);
}
std::string yaml_end(std::string_view name) {
  return fmt::format("# end of the generated {}", name);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool update_generated(const std::string& path, std::string (*generate)(std::string_view),
                      bool check) {
  const std::string before = read_text(path);
  const std::string after = generate(before);
  if (after == before) return true;
  if (check) {
    fmt::print(stderr, "{}: differs from the parameter tables\n", path);
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << after;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
  fmt::print("{}: rewritten\n", path);
  return false;
}

}  // namespace zenith::config::params
