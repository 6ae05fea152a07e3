#pragma once
// The versioned text format of CGE genomes (docs/genome-format.md).
//
// One line per gene, indented by depth for a person to read; a header line
// names the format version and the controller type, and `key values...`
// lines carry the genome's shape and the controller's settings. Every load
// error names the source and the line.

#include <string>
#include <utility>
#include <vector>

#include "evorof/genome/genome.h"

namespace evorof {

/// The version of the genome text format this code writes and reads.
inline constexpr int kGenomeFormatVersion = 1;

/// A `key value...` line that is not a gene nor part of the genome's shape:
/// a controller setting, interpreted by the controller type.
struct GenomeSetting {
  std::string key;
  std::vector<std::string> values;
  int line = 0;  ///< 1-based line in the source
};

/// A parsed genome file.
struct GenomeText {
  std::string type;  ///< the controller type of the header ("ann", "snn", ...)
  Genome genome;
  std::vector<GenomeSetting> settings;
  std::vector<int> gene_lines;  ///< the line of each gene
  std::string source;           ///< file name for error messages

  /// The setting `key`, or null.
  const GenomeSetting* Find(const std::string& key) const;
  /// Throws evorof::Error naming the source, the setting's line and key.
  [[noreturn]] void Fail(const GenomeSetting& setting, const std::string& message) const;
};

/// Reads only the header line: the controller type. Throws evorof::Error
/// (naming `source`, line 1) when the header is missing or of another version.
std::string ReadGenomeType(const std::string& text, const std::string& source);

/// Parses a whole genome file and checks the genome's validity; throws
/// evorof::Error naming the source and the offending line.
GenomeText ParseGenomeText(const std::string& text, const std::string& source);

/// Writes `genome` with the header for `type` and the settings (key, value
/// text) before the genes. Weights are written so that they read back exactly.
std::string WriteGenomeText(const std::string& type,
                            const std::vector<std::pair<std::string, std::string>>& settings,
                            const Genome& genome);

/// The shortest text that reads back as exactly `value`.
std::string FormatExact(double value);

}  // namespace evorof
