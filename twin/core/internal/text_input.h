// Small, locale-independent helpers for reading text inputs (CSV, YAML scalars): whole-file reads
// with an error naming the file, and number parsing with std::from_chars (never strtod/streams,
// whose decimal separator follows the C locale).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twin::internal {

// The file's bytes. Throws InputError naming the file if it cannot be opened or read.
std::string readTextFile(const std::filesystem::path& file);

// Spaces and tabs stripped at both ends.
std::string_view trimBlanks(std::string_view s);

// The runs of non-whitespace characters of `line` (std::isspace on unsigned char), in order: the
// fields of a line of OBJ or ASCII STL.
std::vector<std::string_view> whitespaceFields(std::string_view line);

// The whole of `text` as a number, or nullopt: an optional leading '+', no blanks, no trailing
// characters. Non-finite results ("nan", "inf", overflow) are nullopt too: no input of ours
// carries them legitimately.
std::optional<double> parseFiniteDouble(std::string_view text);
std::optional<std::int64_t> parseInt64(std::string_view text);
std::optional<std::uint64_t> parseUint64(std::string_view text);

// Shortest text that parses back to exactly `value` (std::to_chars).
std::string formatDouble(double value);
// For messages: at most `significant` digits ("169.99735", "170").
std::string formatForMessage(double value, int significant = 8);

// Quoted for messages: 'text' (cut when long). Call it qualified (internal::quoted): unqualified,
// ADL on a std::string argument finds std::quoted too.
std::string quoteForMessage(std::string_view text);
inline std::string quoted(std::string_view text) { return quoteForMessage(text); }

}  // namespace twin::internal
