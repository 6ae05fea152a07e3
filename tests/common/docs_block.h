#pragma once
// Test-only: the text of a docs file between `<!-- keys:NAME -->` and
// `<!-- /keys -->` (the generated key tables), for comparing with the one
// declaration of an options struct (evorof/common/options.h).

#include <fstream>
#include <sstream>
#include <string>

namespace evorof::testing {

/// The block called `name` of the file at `path` (run from the repository root); empty when absent.
inline std::string DocsBlock(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const std::string open = "<!-- keys:" + name + " -->\n";
  const std::size_t begin = all.find(open);
  if (begin == std::string::npos) return "";
  const std::size_t end = all.find("<!-- /keys -->", begin);
  if (end == std::string::npos) return "";
  return all.substr(begin + open.size(), end - begin - open.size());
}

}  // namespace evorof::testing
