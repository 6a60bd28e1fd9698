// Never a partial output file (DESIGN.md): everything is written to a temporary in the target's
// folder and renamed over the target only when complete and flushed.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace twin {

// Calls `write` with a binary stream on a temporary beside `path`, then fsyncs and renames it to
// `path`. If `write` throws, or the stream fails (full disk, read-only folder), the temporary is
// removed, nothing appears at `path`, and an InputError naming `path` is thrown (or the original
// exception rethrown). A target that exists but is not a regular file (a device such as /dev/full,
// a folder) is refused: renaming over it would replace it.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

// Convenience for text/bytes already in memory.
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);

// Throws InputError if `output` names the same file as any of `inputs`.
void checkOutputIsNotInput(const std::filesystem::path& output,
                           const std::vector<std::filesystem::path>& inputs);

}  // namespace twin
